<?xml version="1.0"?>
<!--
  A single pendulum hanging from a cart: the smallest robot the simbody.mobile_manipulator plant
  loads. Used by the physics tests (steady tilt atan(a/g) on a base accelerating at a). The bob is
  a 1 kg sphere of radius 0.02 m at 1 m below the pivot; the rod is massless. The pivot axis is the
  cart's y axis, so accelerating the cart along x swings the bob in the x-z plane.
-->
<robot name="cart_pendulum">
  <link name="cart">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.4 0.4 0.2"/></geometry>
    </collision>
  </link>
  <joint name="pendulum" type="continuous">
    <parent link="cart"/>
    <child link="bob"/>
    <origin xyz="0 0 1.5" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100.0" velocity="20.0"/>
  </joint>
  <link name="bob">
    <inertial>
      <origin xyz="0 0 -1.0" rpy="0 0 0"/>
      <mass valizz=".0"/>
      <inertia ixx="0.00016" ixy="0" ixz="0" iyy="0.00016" iyz="0" izz="0.00016"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -1.0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
</robot>
