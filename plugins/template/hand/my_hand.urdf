<?xml version="1.0"?>
<!-- The template's hand: a planar two-finger gripper, lengths in cm. Replace it with yours.
     Fingers point along palm +y at q = 0; f2 mirrors f1 (axes along -z), so positive angles
     close both fingers towards the centre line. -->
<robot name="my_hand">
  <link name="palm">
    <visual><origin xyz="0 -0.05 0" rpy="0 0 0"/><geometry><box size="1.6 0.1 0.1"/></geometry></visual>
    <collision><origin xyz="0 -0.05 0" rpy="0 0 0"/><geometry><box size="1.6 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="f1_j1" type="revolute">
    <parent link="palm"/>
    <child link="f1_l1"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="10" velocity="1"/>
  </joint>
  <link name="f1_l1">
    <visual><origin xyz="0 0.6 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="1.2"/></geometry></visual>
    <collision><origin xyz="0 0.6 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="1.2"/></geometry></collision>
  </link>
  <joint name="f1_j2" type="revolute">
    <parent link="f1_l1"/>
    <child link="f1_l2"/>
    <origin xyz="0 1.2 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="0.7853981633974483" effort="10" velocity="1"/>
  </joint>
  <link name="f1_l2">
    <visual><origin xyz="0 0.45 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.9"/></geometry></visual>
    <collision><origin xyz="0 0.45 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.9"/></geometry></collision>
  </link>
  <joint name="f2_j1" type="revolute">
    <parent link="palm"/>
    <child link="f2_l1"/>
    <origin xyz="-0.8 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="10" velocity="1"/>
  </joint>
  <link name="f2_l1">
    <visual><origin xyz="0 0.6 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="1.2"/></geometry></visual>
    <collision><origin xyz="0 0.6 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="1.2"/></geometry></collision>
  </link>
  <joint name="f2_j2" type="revolute">
    <parent link="f2_l1"/>
    <child link="f2_l2"/>
    <origin xyz="0 1.2 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.5707963267948966" upper="0.7853981633974483" effort="10" velocity="1"/>
  </joint>
  <link name="f2_l2">
    <visual><origin xyz="0 0.45 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.9"/></geometry></visual>
    <collision><origin xyz="0 0.45 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.9"/></geometry></collision>
  </link>
</robot>
