<?xml version="1.0"?>
<!-- A Barrett-like three-finger hand (after the BarrettHand BH8 layout, not its exact
     dimensions). Lengths in mm. Palm frame: the palm's top face is z = 0, the fingers point
     along +z at rest. Fingers f1 and f2 stand side by side at x = +30 and turn about the palm
     normal together (f2_j1 mimics f1_j1, its axis reversed, so the spread is symmetric, as on
     the BarrettHand); f3, the thumb, stands opposite at x = -30 and does not spread. Each
     finger has a proximal (j2) and a distal (j3) flexion joint; positive flexion closes towards
     the palm centre. The proximal pivots sit 8 mm (a phalanx radius) above the palm's face, on
     knuckles, so that a flexed proximal phalanx clears the palm instead of turning into it. Proximal phalanx 60 mm, distal 40 mm ending in a 7 mm sphere; the
     fingertip contact (0, 0, 40) in *_l3 is its pole. -->
<robot name="barrett_bh">
  <link name="palm">
    <visual><origin xyz="0 0 -0.01" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.02"/></geometry></visual>
    <collision><origin xyz="0 0 -0.01" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.02"/></geometry></collision>
  </link>
  <joint name="f1_j1" type="revolute">
    <parent link="palm"/>
    <child link="f1_l1"/>
    <origin xyz="0.03 0.025 0" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="1000" velocity="1"/>
  </joint>
  <link name="f1_l1">
    <visual><origin xyz="0 0 -0.005" rpy="0 0 0"/><geometry><box size="0.016 0.016 0.01"/></geometry></visual>
  </link>
  <joint name="f1_j2" type="revolute">
    <parent link="f1_l1"/>
    <child link="f1_l2"/>
    <origin xyz="0 0 0.008" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1000" velocity="1"/>
  </joint>
  <link name="f1_l2">
    <visual><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.008" length="0.06"/></geometry></visual>
    <collision><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.008" length="0.06"/></geometry></collision>
  </link>
  <joint name="f1_j3" type="revolute">
    <parent link="f1_l2"/>
    <child link="f1_l3"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1000" velocity="1"/>
  </joint>
  <link name="f1_l3">
    <visual><origin xyz="0 0 0.0165" rpy="0 0 0"/><geometry><cylinder radius="0.007" length="0.033"/></geometry></visual>
    <visual><origin xyz="0 0 0.033" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></visual>
    <collision><origin xyz="0 0 0.0165" rpy="0 0 0"/><geometry><cylinder radius="0.007" length="0.033"/></geometry></collision>
    <collision><origin xyz="0 0 0.033" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <joint name="f2_j1" type="revolute">
    <parent link="palm"/>
    <child link="f2_l1"/>
    <origin xyz="0.03 -0.025 0" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.0" upper="1.0" effort="1000" velocity="1"/>
    <mimic joint="f1_j1" multiplier="1" offset="0"/>
  </joint>
  <link name="f2_l1">
    <visual><origin xyz="0 0 -0.005" rpy="0 0 0"/><geometry><box size="0.016 0.016 0.01"/></geometry></visual>
  </link>
  <joint name="f2_j2" type="revolute">
    <parent link="f2_l1"/>
    <child link="f2_l2"/>
    <origin xyz="0 0 0.008" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1000" velocity="1"/>
  </joint>
  <link name="f2_l2">
    <visual><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.008" length="0.06"/></geometry></visual>
    <collision><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.008" length="0.06"/></geometry></collision>
  </link>
  <joint name="f2_j3" type="revolute">
    <parent link="f2_l2"/>
    <child link="f2_l3"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1000" velocity="1"/>
  </joint>
  <link name="f2_l3">
    <visual><origin xyz="0 0 0.0165" rpy="0 0 0"/><geometry><cylinder radius="0.007" length="0.033"/></geometry></visual>
    <visual><origin xyz="0 0 0.033" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></visual>
    <collision><origin xyz="0 0 0.0165" rpy="0 0 0"/><geometry><cylinder radius="0.007" length="0.033"/></geometry></collision>
    <collision><origin xyz="0 0 0.033" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <joint name="f3_base_joint" type="fixed">
    <parent link="palm"/>
    <child link="f3_l1"/>
    <origin xyz="-0.03 0 0" rpy="0 0 0"/>
  </joint>
  <link name="f3_l1">
    <visual><origin xyz="0 0 -0.005" rpy="0 0 0"/><geometry><box size="0.016 0.016 0.01"/></geometry></visual>
  </link>
  <joint name="f3_j2" type="revolute">
    <parent link="f3_l1"/>
    <child link="f3_l2"/>
    <origin xyz="0 0 0.008" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1000" velocity="1"/>
  </joint>
  <link name="f3_l2">
    <visual><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.008" length="0.06"/></geometry></visual>
    <collision><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.008" length="0.06"/></geometry></collision>
  </link>
  <joint name="f3_j3" type="revolute">
    <parent link="f3_l2"/>
    <child link="f3_l3"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1000" velocity="1"/>
  </joint>
  <link name="f3_l3">
    <visual><origin xyz="0 0 0.0165" rpy="0 0 0"/><geometry><cylinder radius="0.007" length="0.033"/></geometry></visual>
    <visual><origin xyz="0 0 0.033" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></visual>
    <collision><origin xyz="0 0 0.0165" rpy="0 0 0"/><geometry><cylinder radius="0.007" length="0.033"/></geometry></collision>
    <collision><origin xyz="0 0 0.033" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
</robot>
