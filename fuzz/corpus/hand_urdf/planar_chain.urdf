<robot name="planar">
  <link name="palm"/>
  <joint name="j1" type="revolute"><parent link="palm"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/></joint>
  <link name="l1"/>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="1 0 0"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="1" effort="1" velocity="1"/><mimic joint="j1"/></joint>
  <link name="l2"/>
</robot>
