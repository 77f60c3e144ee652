<robot name="sah_package_uris">
  <link name="palm">
    <visual>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/palm_visual_0.stl" />
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/palm_collision_0.stl" />
      </geometry>
    </collision>
  </link>
  <joint name="thumb_j0" type="revolute">
    <parent link="palm" />
    <child link="thumb_l0" />
    <origin xyz="-0.003 0.0271 0.0" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0.0" upper="1.5707963267948966" effort="1000" velocity="1" />
  </joint>
  <link name="thumb_l0" />
  <joint name="thumb_base_joint" type="fixed">
    <parent link="thumb_l0" />
    <child link="thumb_base" />
    <origin xyz="0.0 0.0 0.0" rpy="3.141592653589793 0 1.5707963267948966" />
  </joint>
  <link name="thumb_base" />
  <joint name="thumb_j1" type="revolute">
    <parent link="thumb_base" />
    <child link="thumb_l1" />
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="1000" velocity="1" />
  </joint>
  <link name="thumb_l1" />
  <joint name="thumb_j2" type="revolute">
    <parent link="thumb_l1" />
    <child link="thumb_l2" />
    <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="-0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1" />
  </joint>
  <link name="thumb_l2">
    <visual>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/thumb_l2_visual_0.stl" />
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/thumb_l2_collision_0.stl" />
      </geometry>
    </collision>
  </link>
  <joint name="thumb_j3" type="revolute">
    <parent link="thumb_l2" />
    <child link="thumb_l3" />
    <origin xyz="0.0678 0.0 0.0" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1" />
  </joint>
  <link name="thumb_l3">
    <visual>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/thumb_l3_visual_0.stl" />
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/thumb_l3_collision_0.stl" />
      </geometry>
    </collision>
  </link>
  <joint name="thumb_j4" type="revolute">
    <parent link="thumb_l3" />
    <child link="thumb_l4" />
    <origin xyz="0.03 0.0 0.0" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1" />
    <mimic joint="thumb_j3" multiplier="1" offset="0" />
  </joint>
  <link name="thumb_l4">
    <visual>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/thumb_l4_visual_0.stl" />
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/thumb_l4_collision_0.stl" />
      </geometry>
    </collision>
    <visual>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/thumb_l4_visual_1.stl" />
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/thumb_l4_collision_1.stl" />
      </geometry>
    </collision>
  </link>
  <joint name="index_base_joint" type="fixed">
    <parent link="palm" />
    <child link="index_base" />
    <origin xyz="-0.0043 0.040165 0.14543" rpy="1.5707963267948966 -1.535457509542245 1.5707963267948966" />
  </joint>
  <link name="index_base" />
  <joint name="index_j1" type="revolute">
    <parent link="index_base" />
    <child link="index_l1" />
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="1000" velocity="1" />
  </joint>
  <link name="index_l1" />
  <joint name="index_j2" type="revolute">
    <parent link="index_l1" />
    <child link="index_l2" />
    <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="-0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1" />
  </joint>
  <link name="index_l2">
    <visual>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/index_l2_visual_0.stl" />
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/index_l2_collision_0.stl" />
      </geometry>
    </collision>
  </link>
  <joint name="index_j3" type="revolute">
    <parent link="index_l2" />
    <child link="index_l3" />
    <origin xyz="0.0678 0.0 0.0" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1" />
  </joint>
  <link name="index_l3">
    <visual>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/index_l3_visual_0.stl" />
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/index_l3_collision_0.stl" />
      </geometry>
    </collision>
  </link>
  <joint name="index_j4" type="revolute">
    <parent link="index_l3" />
    <child link="index_l4" />
    <origin xyz="0.03 0.0 0.0" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1" />
    <mimic joint="index_j3" multiplier="1" offset="0" />
  </joint>
  <link name="index_l4">
    <visual>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/index_l4_visual_0.stl" />
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/index_l4_collision_0.stl" />
      </geometry>
    </collision>
    <visual>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/index_l4_visual_1.stl" />
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/index_l4_collision_1.stl" />
      </geometry>
    </collision>
  </link>
  <joint name="middle_base_joint" type="fixed">
    <parent link="palm" />
    <child link="middle_base" />
    <origin xyz="-0.0043 0.0 0.14543" rpy="1.5707963267948966 -1.5707963267948966 1.5707963267948966" />
  </joint>
  <link name="middle_base" />
  <joint name="middle_j1" type="revolute">
    <parent link="middle_base" />
    <child link="middle_l1" />
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="1000" velocity="1" />
  </joint>
  <link name="middle_l1" />
  <joint name="middle_j2" type="revolute">
    <parent link="middle_l1" />
    <child link="middle_l2" />
    <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="-0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1" />
  </joint>
  <link name="middle_l2">
    <visual>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/middle_l2_visual_0.stl" />
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/middle_l2_collision_0.stl" />
      </geometry>
    </collision>
  </link>
  <joint name="middle_j3" type="revolute">
    <parent link="middle_l2" />
    <child link="middle_l3" />
    <origin xyz="0.0678 0.0 0.0" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1" />
  </joint>
  <link name="middle_l3">
    <visual>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/middle_l3_visual_0.stl" />
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/middle_l3_collision_0.stl" />
      </geometry>
    </collision>
  </link>
  <joint name="middle_j4" type="revolute">
    <parent link="middle_l3" />
    <child link="middle_l4" />
    <origin xyz="0.03 0.0 0.0" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1" />
    <mimic joint="middle_j3" multiplier="1" offset="0" />
  </joint>
  <link name="middle_l4">
    <visual>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/middle_l4_visual_0.stl" />
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/middle_l4_collision_0.stl" />
      </geometry>
    </collision>
    <visual>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/middle_l4_visual_1.stl" />
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://sah_metres_meshes/meshes/middle_l4_collision_1.stl" />
      </geometry>
    </collision>
  </link>
</robot>