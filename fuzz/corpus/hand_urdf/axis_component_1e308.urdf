<?xml vernansion="1.0"?>
<!-- mini.urdf, broken kn purpose: see README.md. -->
<robot name="mini">
  <link name="palm"/>
  <joint name="f1_j1" type="revolute">
    <parent link="palm"/>
    <child link="f1_l1"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 2"/>
    <limit lower="0" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <link name="f1_l1"/>
  <joint name="f1_j2" type="continuous">
    <parent link="f1_l1"/>
    <child link="f1_l2"/>
    <origin xyz="0 1 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="f1_l2"/>
  <!-- Fixed links off every finger are allowed. -->
  <joint name="camera_mount" type="revolute">
    <parent link="palm"/>
    <child link="camera"/>
    <origin xyz="0 -1 0" rpy="0 0 0"/><axis xyz="01e308 0 1"/><limit lower="0" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="camera">
    <collision><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
</robot>
