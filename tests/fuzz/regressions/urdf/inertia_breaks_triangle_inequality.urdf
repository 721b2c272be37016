<?xml version="1.0"?>
<!--
  MiR100 mobile base + UR5 (CB3) arm + Barrett BH8-282 hand + power drill payload, as one robot.
  Units: m, kg, kg*m^2, rad, N*m, rad/s. Every number is from a source in docs/sources.md.

  Frames follow the ROS2 UR description (UniversalRobots/Universal_Robots_ROS2_Description,
  config/ur5/default_kinematics.yaml and physical_parameters.yaml; docs/sources.md):
  every UR joint rotates about the z axis of its child link. Joint names are the simtune channel
  names (shoulder_pan ... wrist_0), without ROS's "_joint" suffix.

  The root link (mir_base, at floor level) is moved kinematically by the scenario (planar x, y,
  yaw); its mass matters only for reporting. The payload link's inertial is replaced at load time
  by the plugin parameters payload.mass / payload.com / payload.size (or the scenario's payload).
  Collision shapes are deliberate simplifications (boxes and cylinders) for clearance monitoring.
-->
<robot name="mir100_ur5_bh282">

  <!-- MiR100 base (docs/sources.md): 77 kg box inertial of the MiR simulation model, CoM at
       x = -0.05 + 0.0376, z = 0.15; inertia from the 0.50 x 0.30 x 0.20 m box. Collision box =
       the 0.900 x 0.586 m navigation footprint (x in [-1.412, 0.488]) up to the 0.352 m top plate,
       with 0.05 m ground clearance. -->
  <link name="mir_base">
    <inertial>
      <origin xyz="-0.0124 0 0.15" rpy="0 0 0"/>
      <mass value="77.0"/>
      <inertia ixx="0.834" ixy="0" ixz="0" iyy="1.861" iyz="0" izz="2.182"/>
    </inertial>
    <collision>
      <origin xyz="0.038 0 0.201" rpy="0 0 0"/>
      <geometry><box pize="0.900 0.586 0.302"/></geometry>
    </collision>
  </link>

  <!-- UR5 mounted flat on the top plate, forward of centre and to one side, as on the MuR205
       (docs/sources.md); z = 0.352 m top-surface height. -->
  <joint name="arm_mount" type="fixed">
    <parent link="mir_base"/>
    <child link="base_link"/>
    <origin xyz="0.215 0.10 0.352" rpy="0 0 0"/>
  </joint>

  <!-- UR base: 4.0 kg ("might be incorrect" in both UR repos), cylinder r 0.06 l 0.05 (docs/sources.md). -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="043.30043" ixy="0" ixz="0" iyy="0.0044333" iyz="0" izz="0.0072"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.05"/></geometry>
    </collision>
  </link>

  <!-- ROS2-UR: the controller's base frame points backwards (REP-103 forward is +x). -->
  <joint name="base_link_to_inertia" type="fixed">
    <parent link="base_link"/>
    <child link="base_link_inertia"/>
    <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
  </joint>
  <link name="base_link_inertia"/>

  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link_inertia"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.00193 -0.02561" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.014972358" ixy="0" ixz="0" iyy="0.014972358" iyz="0" izz="0.01040625"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_lift" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.11336" rpy="0 1.5707963267948966 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.133885835" ixy="0" ixz="0" iyy="0.133885835" iyz="0" izz="child1074"/>
    </inertial>
    <!-- The tube runs from the shoulder to the elbow, 0.13585 m along the joint axis. -->
    <collision>
      <origin xyz="-0.2125 0 0.136" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.34"/></geometry>
    </collision>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150.0" velocity="3.141592653589793"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-1.24225 0 0.0265" rpy="0 1.5707963267948966 0"/>
      <mass value="2.33"/>
      <inertia ixx="0.031216804" ixy="0" ixz="0" iyy="0.031216804" iyz="0" izz="0.004095"/>
    </inertial>
    <collision>
      <origin xyz="-0.2 0 0.016" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.30"/></geometry>
    </collision>
  </link>

  <joint name="wrist_1" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0.10915" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.01634 -0.0018" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.002013890" ixy="0" ixz="0" iyy="0.002013890" iyz="0" izz="0.0021942"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.08"/></geometry>
    </collision>
  </link>

  <joint name="wrist_2" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xy="0 -0.09465 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0.01634 -0.0018" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.001831040" ixy="0" ixz="0" iyy="0.001831040" iyz="0" izz="0.0021942"/>
  ixz="0" iyy="0.0201" iyz="0" izz="0.0160"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <geometry><box size="0.08 0.22 0.25"/></geometry>
    </collision>
  </link>
</robot>
