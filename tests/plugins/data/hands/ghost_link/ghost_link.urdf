<?xml version="1.0"?>
<!-- One planar finger; its sidecar names a tip link, f1_l9, that is not here. -->
<robot name="ghost_link">
  <link name="palm"/>
  <joint name="f1_j1" type="revolute">
    <parent link="palm"/>
    <child link="f1_l1"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <link name="f1_l1"/>
</robot>
