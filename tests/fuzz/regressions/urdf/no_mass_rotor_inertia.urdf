<?xml version="1.0"?>
<!-- A revolute joint moving a link without mass: the plant's reflected rotor inertia would have
     given Simbody a body with inertia but no mass (an internal assertion). -->
<robot name="massless_child">
  <link name="base">
    <inertial><mass value="1.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="j" type="continuous">
    <parent link="base"/>
    <child link="tip"/>
    <axis xyz="0 0 1"/>
    <limit effort="10.0" velocity="1.0"/>
  </joint>
  <link name="tip"/>
</robot>
