<?xml version="1.0"?>
<robot name="shapes">
  <link name="palm">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="1 2 3"/></geometry></visual>
    <collision><geometry><cylinder radius="0.5" length="2"/></geometry></collision>
  </link>
  <joint name="a" type="revolute">
    <parent link="palm"/><child link="l1"/>
    <origin xyz="1 0 0" rpy="0 0 1.57"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="l1"><collision><geometry><sphere radius="0.2"/></geometry></collision></link>
  <joint name="b" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 1 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="2" effort="1" velocity="1"/>
    <mimic joint="a" multiplier="0.5" offset="0.1"/>
  </joint>
  <link name="l2"><visual><geometry><mesh filename="missing.stl" scale="1 1 1"/></geometry></visual></link>
  <joint name="c" type="continuous">
    <parent link="palm"/><child link="l3"/><axis xyz="0 1 0"/>
  </joint>
  <link name="l3"/>
  <joint name="d" type="fixed"><parent link="l3"/><child link="l4"/></joint>
  <link name="l4"/>
</robot>
