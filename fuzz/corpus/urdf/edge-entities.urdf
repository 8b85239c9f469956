<?xml version="1.0"?>
<!DOCTYPE robot [ <!ENTITY m "1.5"> <!ENTITY x SYSTEM "file:///etc/passwd"> ]>
<robot name="ent&amp;&#x1;&#27;">
  <!-- comment --><link name="base"/>
  <joint name="j&lt;1&gt;" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1e-300"/>
  <limit lower="1e308" upper="-1e308" effort="-1" velocity="-2"/></joint>
  <link name="a"><inertial><origin xyz="1e200 0 0" rpy="1e20 0 0"/><mass value="&m;"/><inertia ixx="1e-320" iyy="0" izz="1e308" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <![CDATA[ <link name="x"/> ]]>
</robot>
