<?xml version="1.0"?>
<!-- Planar two-finger hand of Rosales et al. 2012, Example 1 (lengths in cm).
     Finger 2 is the mirror image of finger 1: its axes point along -z, so a positive angle
     closes either finger towards the palm's centre line (x = 0). At q = 0 both fingers
     point along palm +y. Limits: q1 in [0, 90] deg, q2 in [-90, 45] deg.
     The distal phalanges' collision geometry ends in the fingertip pad of the sidecar (a
     0.05 cm sphere centred 0.95 along the phalanx, pole at the contact point (0, 1, 0)), so
     that a pad contact touching tangentially leaves no corner of a flat end in the object. -->
<robot name="planar_two_finger">
  <link name="palm">
    <visual><origin xyz="0 -0.0005 0" rpy="0 0 0"/><geometry><box size="0.02 0.001 0.001"/></geometry></visual>
    <collision><origin xyz="0 -0.0005 0" rpy="0 0 0"/><geometry><box size="0.02 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="f1_j1" type="revolute">
    <parent link="palm"/>
    <child link="f1_l1"/>
    <origin xyz="0.01 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="10" velocity="1"/>
  </joint>
  <link name="f1_l1">
    <visual><origin xyz="0 0.005 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.0005" length="0.01"/></geometry></visual>
    <collision><origin xyz="0 0.005 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.0005" length="0.01"/></geometry></collision>
  </link>
  <joint name="f1_j2" type="revolute">
    <parent link="f1_l1"/>
    <child link="f1_l2"/>
    <origin xyz="0 0.01 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="0.7853981633974483" effort="10" velocity="1"/>
  </joint>
  <link name="f1_l2">
    <visual><origin xyz="0 0.005 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.0005" length="0.01"/></geometry></visual>
    <collision><origin xyz="0 0.00475 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.0005" length="0.0095"/></geometry></collision>
    <collision><origin xyz="0 0.0095 0" rpy="0 0 0"/><geometry><sphere radius="0.0005"/></geometry></collision>
  </link>
  <joint name="f2_j1" type="revolute">
    <parent link="palm"/>
    <child link="f2_l1"/>
    <origin xyz="-0.01 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="10" velocity="1"/>
  </joint>
  <link name="f2_l1">
    <visual><origin xyz="0 0.005 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.0005" length="0.01"/></geometry></visual>
    <collision><origin xyz="0 0.005 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.0005" length="0.01"/></geometry></collision>
  </link>
  <joint name="f2_j2" type="revolute">
    <parent link="f2_l1"/>
    <child link="f2_l2"/>
    <origin xyz="0 0.01 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.5707963267948966" upper="0.7853981633974483" effort="10" velocity="1"/>
  </joint>
  <link name="f2_l2">
    <visual><origin xyz="0 0.005 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.0005" length="0.01"/></geometry></visual>
    <collision><origin xyz="0 0.00475 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.0005" length="0.0095"/></geometry></collision>
    <collision><origin xyz="0 0.0095 0" rpy="0 0 0"/><geometry><sphere radius="0.0005"/></geometry></collision>
  </link>
</robot>
