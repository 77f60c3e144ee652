<?xml version="1.0"?>
<!-- Schunk Anthropomorphic Hand (SAH), thumb, index and middle finger, as read by
     docs/hand-format.md from Rosales et al. 2012, Example 2 (Table III). Lengths in mm.
     Palm frame: the palm front faces -x, the fingers point along +z at rest.
     Finger phalanges extend along their link x axes; the fingertip contact point is
     (29.5, 0, 0) in *_l4, the pole of the rounded fingertip: the distal phalanx is a
     10 mm cylinder ending in a 10 mm sphere centred at (19.5, 0, 0), which is also the
     fingertip pad of the sidecar. The j4 joints follow j3 (mimic). -->
<robot name="schunk_sah">
  <link name="palm">
    <visual><origin xyz="0.0107 0 0.08" rpy="0 0 0"/><geometry><box size="0.03 0.09 0.11"/></geometry></visual>
    <collision><origin xyz="0.0107 0 0.08" rpy="0 0 0"/><geometry><box size="0.03 0.09 0.11"/></geometry></collision>
  </link>
  <joint name="thumb_j0" type="revolute">
    <parent link="palm"/>
    <child link="thumb_l0"/>
    <origin xyz="-0.003 0.0271 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1000" velocity="1"/>
  </joint>
  <link name="thumb_l0"/>
  <joint name="thumb_base_joint" type="fixed">
    <parent link="thumb_l0"/>
    <child link="thumb_base"/>
    <origin xyz="0 0 0" rpy="3.141592653589793 0 1.5707963267948966"/>
  </joint>
  <link name="thumb_base"/>
  <joint name="thumb_j1" type="revolute">
    <parent link="thumb_base"/>
    <child link="thumb_l1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="1000" velocity="1"/>
  </joint>
  <link name="thumb_l1"/>
  <joint name="thumb_j2" type="revolute">
    <parent link="thumb_l1"/>
    <child link="thumb_l2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1"/>
  </joint>
  <link name="thumb_l2">
    <visual><origin xyz="0.0339 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.009" length="0.0678"/></geometry></visual>
    <collision><origin xyz="0.0339 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.009" length="0.0678"/></geometry></collision>
  </link>
  <joint name="thumb_j3" type="revolute">
    <parent link="thumb_l2"/>
    <child link="thumb_l3"/>
    <origin xyz="0.0678 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1"/>
  </joint>
  <link name="thumb_l3">
    <visual><origin xyz="0.015 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.0085" length="0.03"/></geometry></visual>
    <collision><origin xyz="0.015 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.0085" length="0.03"/></geometry></collision>
  </link>
  <joint name="thumb_j4" type="revolute">
    <parent link="thumb_l3"/>
    <child link="thumb_l4"/>
    <origin xyz="0.03 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1"/>
    <mimic joint="thumb_j3" multiplier="1" offset="0"/>
  </joint>
  <link name="thumb_l4">
    <visual><origin xyz="0.00975 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="0.0195"/></geometry></visual>
    <collision><origin xyz="0.00975 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="0.0195"/></geometry></collision>
    <visual><origin xyz="0.0195 0 0" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry></visual>
    <collision><origin xyz="0.0195 0 0" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
  <joint name="index_base_joint" type="fixed">
    <parent link="palm"/>
    <child link="index_base"/>
    <origin xyz="-0.0043 0.040165 0.14543" rpy="1.5707963267948966 -1.535457509542245 1.5707963267948966"/>
  </joint>
  <link name="index_base"/>
  <joint name="index_j1" type="revolute">
    <parent link="index_base"/>
    <child link="index_l1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="1000" velocity="1"/>
  </joint>
  <link name="index_l1"/>
  <joint name="index_j2" type="revolute">
    <parent link="index_l1"/>
    <child link="index_l2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1"/>
  </joint>
  <link name="index_l2">
    <visual><origin xyz="0.0339 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.009" length="0.0678"/></geometry></visual>
    <collision><origin xyz="0.0339 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.009" length="0.0678"/></geometry></collision>
  </link>
  <joint name="index_j3" type="revolute">
    <parent link="index_l2"/>
    <child link="index_l3"/>
    <origin xyz="0.0678 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1"/>
  </joint>
  <link name="index_l3">
    <visual><origin xyz="0.015 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.0085" length="0.03"/></geometry></visual>
    <collision><origin xyz="0.015 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.0085" length="0.03"/></geometry></collision>
  </link>
  <joint name="index_j4" type="revolute">
    <parent link="index_l3"/>
    <child link="index_l4"/>
    <origin xyz="0.03 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1"/>
    <mimic joint="index_j3" multiplier="1" offset="0"/>
  </joint>
  <link name="index_l4">
    <visual><origin xyz="0.00975 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="0.0195"/></geometry></visual>
    <collision><origin xyz="0.00975 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="0.0195"/></geometry></collision>
    <visual><origin xyz="0.0195 0 0" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry></visual>
    <collision><origin xyz="0.0195 0 0" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
  <joint name="middle_base_joint" type="fixed">
    <parent link="palm"/>
    <child link="middle_base"/>
    <origin xyz="-0.0043 0 0.14543" rpy="1.5707963267948966 -1.5707963267948966 1.5707963267948966"/>
  </joint>
  <link name="middle_base"/>
  <joint name="middle_j1" type="revolute">
    <parent link="middle_base"/>
    <child link="middle_l1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="1000" velocity="1"/>
  </joint>
  <link name="middle_l1"/>
  <joint name="middle_j2" type="revolute">
    <parent link="middle_l1"/>
    <child link="middle_l2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1"/>
  </joint>
  <link name="middle_l2">
    <visual><origin xyz="0.0339 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.009" length="0.0678"/></geometry></visual>
    <collision><origin xyz="0.0339 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.009" length="0.0678"/></geometry></collision>
  </link>
  <joint name="middle_j3" type="revolute">
    <parent link="middle_l2"/>
    <child link="middle_l3"/>
    <origin xyz="0.0678 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1"/>
  </joint>
  <link name="middle_l3">
    <visual><origin xyz="0.015 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.0085" length="0.03"/></geometry></visual>
    <collision><origin xyz="0.015 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.0085" length="0.03"/></geometry></collision>
  </link>
  <joint name="middle_j4" type="revolute">
    <parent link="middle_l3"/>
    <child link="middle_l4"/>
    <origin xyz="0.03 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.06981317007977318" upper="1.3089969389957472" effort="1000" velocity="1"/>
    <mimic joint="middle_j3" multiplier="1" offset="0"/>
  </joint>
  <link name="middle_l4">
    <visual><origin xyz="0.00975 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="0.0195"/></geometry></visual>
    <collision><origin xyz="0.00975 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="0.0195"/></geometry></collision>
    <visual><origin xyz="0.0195 0 0" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry></visual>
    <collision><origin xyz="0.0195 0 0" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
</robot>
