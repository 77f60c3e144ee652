<?xml version="1.0"?>
<!-- An Allegro-class hand: four fingers of four revolute joints, the fourth finger an opposed
     thumb, 16 dofs. Lengths in metres. Kinematic dimensions and joint limits are those of the
     published Allegro Hand v4 (right) description: finger bases 43.5 mm apart and tilted by
     5 deg, phalanx joint spacings 16.4, 54.0 and 38.4 mm, distal tip frame at 26.7 mm with a
     12 mm fingertip radius; thumb base at (-18.2, 19.333, -45.987) mm, thumb spacings 17.7,
     51.4 and 42.3 mm. The collision geometry is primitive and the project's own: each
     phalanx a cylinder of 12 mm radius along its link z axis, each distal phalanx ending in
     a 12 mm sphere (the fingertip pad of the sidecar), the palm the published
     40.8 x 113 x 95 mm box. The thumb's short second link collides as a sphere at its far
     joint: its cylinder would start inside the palm box, where the real hand's palm is
     cut away for it; its first link, a sphere at the joint, lies within the palm.
     Palm frame: the fingers point along +z at rest and flex towards +x (the palm's front).
     Each finger: j0 turns the finger about its own axis (ab/adduction once it flexes),
     j1-j3 flex it about link y. The thumb: j0 swings it into opposition, j1 turns it about
     its axis, j2 and j3 flex it. Efforts are the hand's rated 0.7 N m. -->
<robot name="allegro_class">
  <link name="palm">
    <visual><origin xyz="-0.0093 0 -0.0475" rpy="0 0 0"/><geometry><box size="0.0408 0.113 0.095"/></geometry></visual>
    <collision><origin xyz="-0.0093 0 -0.0475" rpy="0 0 0"/><geometry><box size="0.0408 0.113 0.095"/></geometry></collision>
  </link>
  <joint name="index_j0" type="revolute">
    <parent link="palm"/>
    <child link="index_l0"/>
    <origin xyz="0 0.0435 -0.001542" rpy="-0.0872665 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="6"/>
  </joint>
  <link name="index_l0">
    <visual><origin xyz="0 0 0.0082" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0164"/></geometry></visual>
    <collision><origin xyz="0 0 0.0082" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0164"/></geometry></collision>
  </link>
  <joint name="index_j1" type="revolute">
    <parent link="index_l0"/>
    <child link="index_l1"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="6"/>
  </joint>
  <link name="index_l1">
    <visual><origin xyz="0 0 0.027" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.054"/></geometry></visual>
    <collision><origin xyz="0 0 0.027" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.054"/></geometry></collision>
  </link>
  <joint name="index_j2" type="revolute">
    <parent link="index_l1"/>
    <child link="index_l2"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="6"/>
  </joint>
  <link name="index_l2">
    <visual><origin xyz="0 0 0.0192" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0384"/></geometry></visual>
    <collision><origin xyz="0 0 0.0192" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0384"/></geometry></collision>
  </link>
  <joint name="index_j3" type="revolute">
    <parent link="index_l2"/>
    <child link="index_l3"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="6"/>
  </joint>
  <link name="index_l3">
    <visual><origin xyz="0 0 0.01335" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0267"/></geometry></visual>
    <collision><origin xyz="0 0 0.01335" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0267"/></geometry></collision>
    <visual><origin xyz="0 0 0.0267" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></visual>
    <collision><origin xyz="0 0 0.0267" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <joint name="middle_j0" type="revolute">
    <parent link="palm"/>
    <child link="middle_l0"/>
    <origin xyz="0 0 0.0007" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="6"/>
  </joint>
  <link name="middle_l0">
    <visual><origin xyz="0 0 0.0082" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0164"/></geometry></visual>
    <collision><origin xyz="0 0 0.0082" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0164"/></geometry></collision>
  </link>
  <joint name="middle_j1" type="revolute">
    <parent link="middle_l0"/>
    <child link="middle_l1"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="6"/>
  </joint>
  <link name="middle_l1">
    <visual><origin xyz="0 0 0.027" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.054"/></geometry></visual>
    <collision><origin xyz="0 0 0.027" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.054"/></geometry></collision>
  </link>
  <joint name="middle_j2" type="revolute">
    <parent link="middle_l1"/>
    <child link="middle_l2"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="6"/>
  </joint>
  <link name="middle_l2">
    <visual><origin xyz="0 0 0.0192" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0384"/></geometry></visual>
    <collision><origin xyz="0 0 0.0192" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0384"/></geometry></collision>
  </link>
  <joint name="middle_j3" type="revolute">
    <parent link="middle_l2"/>
    <child link="middle_l3"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="6"/>
  </joint>
  <link name="middle_l3">
    <visual><origin xyz="0 0 0.01335" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0267"/></geometry></visual>
    <collision><origin xyz="0 0 0.01335" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0267"/></geometry></collision>
    <visual><origin xyz="0 0 0.0267" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></visual>
    <collision><origin xyz="0 0 0.0267" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <joint name="ring_j0" type="revolute">
    <parent link="palm"/>
    <child link="ring_l0"/>
    <origin xyz="0 -0.0435 -0.001542" rpy="0.0872665 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="6"/>
  </joint>
  <link name="ring_l0">
    <visual><origin xyz="0 0 0.0082" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0164"/></geometry></visual>
    <collision><origin xyz="0 0 0.0082" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0164"/></geometry></collision>
  </link>
  <joint name="ring_j1" type="revolute">
    <parent link="ring_l0"/>
    <child link="ring_l1"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="6"/>
  </joint>
  <link name="ring_l1">
    <visual><origin xyz="0 0 0.027" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.054"/></geometry></visual>
    <collision><origin xyz="0 0 0.027" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.054"/></geometry></collision>
  </link>
  <joint name="ring_j2" type="revolute">
    <parent link="ring_l1"/>
    <child link="ring_l2"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="6"/>
  </joint>
  <link name="ring_l2">
    <visual><origin xyz="0 0 0.0192" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0384"/></geometry></visual>
    <collision><origin xyz="0 0 0.0192" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0384"/></geometry></collision>
  </link>
  <joint name="ring_j3" type="revolute">
    <parent link="ring_l2"/>
    <child link="ring_l3"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="6"/>
  </joint>
  <link name="ring_l3">
    <visual><origin xyz="0 0 0.01335" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0267"/></geometry></visual>
    <collision><origin xyz="0 0 0.01335" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0267"/></geometry></collision>
    <visual><origin xyz="0 0 0.0267" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></visual>
    <collision><origin xyz="0 0 0.0267" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <joint name="thumb_j0" type="revolute">
    <parent link="palm"/>
    <child link="thumb_l0"/>
    <origin xyz="-0.0182 0.019333 -0.045987" rpy="0 -1.65806 -1.5708"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0.263" upper="1.396" effort="0.7" velocity="6"/>
  </joint>
  <link name="thumb_l0">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <joint name="thumb_j1" type="revolute">
    <parent link="thumb_l0"/>
    <child link="thumb_l1"/>
    <origin xyz="-0.027 0.005 0.0399" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.105" upper="1.163" effort="0.7" velocity="6"/>
  </joint>
  <link name="thumb_l1">
    <visual><origin xyz="0 0 0.00885" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0177"/></geometry></visual>
    <collision><origin xyz="0 0 0.0177" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <joint name="thumb_j2" type="revolute">
    <parent link="thumb_l1"/>
    <child link="thumb_l2"/>
    <origin xyz="0 0 0.0177" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.189" upper="1.644" effort="0.7" velocity="6"/>
  </joint>
  <link name="thumb_l2">
    <visual><origin xyz="0 0 0.0257" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0514"/></geometry></visual>
    <collision><origin xyz="0 0 0.0257" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0514"/></geometry></collision>
  </link>
  <joint name="thumb_j3" type="revolute">
    <parent link="thumb_l2"/>
    <child link="thumb_l3"/>
    <origin xyz="0 0 0.0514" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.162" upper="1.719" effort="0.7" velocity="6"/>
  </joint>
  <link name="thumb_l3">
    <visual><origin xyz="0 0 0.02115" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0423"/></geometry></visual>
    <collision><origin xyz="0 0 0.02115" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.0423"/></geometry></collision>
    <visual><origin xyz="0 0 0.0423" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></visual>
    <collision><origin xyz="0 0 0.0423" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
</robot>
