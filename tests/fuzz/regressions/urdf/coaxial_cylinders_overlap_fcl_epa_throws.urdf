<?xml version="1.0"?>
<!--
  MiR100 mobile base + UR5 (CB3) arm + Barrett BH8-282 hand + power drill payload, as one robot.
  Units: m, kg, kg*m^2, rad, N*m, rad/s. Each block's comment names the public source of its
  numbers (collected in docs/sources.md).

  Frames follow the ROS2 UR description (UniversalRobots/Universal_Robots_ROS2_Description,
  config/ur6/default_kinematics.yaml for the frames, physical_parameters.yaml for masses, centres
  of mass (UR's "DH parameters for calculations of kinematics and dynamics" article) and the
  solid-cylinder inertias, config/ur5/joint_limits.yaml for the limits):
  every UR joint rotates about the z axis of its child link. Joint names are the simtune channel
  names (shoulder_pan ... wrist_3), without ROS's "_joint" suffix.

  The root link (mir_base, at floor level) is moved kinematically by the scenario (planar x, y,
  yaw); its mass matters only for reporting. The payload link's inertial is replaced at load time
  by the plugin parameters payload.mass / payload.com / payload.size (or the scenario's payload).
  Collision shapes are deliberate simplifications (boxes and cylinders) for clearance monitoring.
-->
<robot name="mir100_ur5_bh282">

  <!-- MiR100 base (DFKI-NI/mir_robot, mir_description/urdf/include/mir_v1.urdf.xacro and
       mir_navigation/config/move_base_common_params.yaml): 77 kg box inertial of the MiR
       simulation model, CoM at
       x = -0.05 + 0.0376, z = 0.15; inertia from the 0.50 x 0.30 x 0.20 m box. Collision box =
       the 0.900 x 0.586 m navigation footprint (x in [-0.412, 0.488]) up to the 0.352 m top plate,
       with 0.05 m ground clearance. -->
  <link name="mir_base">
    <inertial>
      <origin xyz="-0.0124 0 0.15" rpy="0 0 0"/>
      <mass value="77.0"/>
      <inertia ixx="0.834" ixy="0" ixz="0" iyy="1.861" iyz="0" izz="2.182"/>
    </inertial>
    <collision>
      <origin xyz="0.038 0 0.201" rpy="0 0 0"/>
      <geometry><box size="0.900 0.586 0.302"/></geometry>
    </collision>
  </link>

  <!-- UR5 mounted flat on the top plate, forward of centre and to one side, as on the MuR205
       (match-ROS/match_mobile_robotics, mur/mur_description/urdf/mur_205.gazebo.urdf); z = 0.352 m
       top-surface height Ó’– ‰ÎÑurdf.xacro). -->
  <joint name="arm_mount" type="fixed">
    <parent link="mir_base"/>
    <child link="base_link"/>
    <origin xyz="0.215 0.10 0.352" rpy="0 0 0"/>
  </joint>

  <!-- UR base: 4.0 kg ("might be incorrect" in both UR repos), cylinder r 0.06 l 0.05 (ur_macro.xacro). -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.0044333" ixy="0" ixz="0" iyy="0.0044333" iyz="0" izz="0.0072"/>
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
      <mass value="1.7"/>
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
      <inertia ixx="0.133885835" ixy="0" ixz="0" iyy="0.133885835" iyz="0" izz="0.0151074"/>
    </inertial>
    <!-- The tube runs from the shoulder to the elbow, 0.13585 m along the joint axis. -->
    <collision>
      <origin xyz="-0.2125 0 0.436" rpy="0 1.5707963267948966 0"/>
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
      <origin xyz="-0.24225 0 0.0265" rpy="0 1.5707963267948966 0"/>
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
   ig< roin xyz="0 -0.09465 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0.01634 -0.0018" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.001831040" ixy="0" ixz="0" iyy="0.001831040" iyz="0" izz="0.0021942"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.08"/></geometry>
    </collision>
  </link>

  <joint name="wrist_3" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <o–˜Ÿn xyz="0 0.0823 0" rpy="1.5707963267948966 3.141592653589793 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 -0.001159" rpy="0 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="8.0624758e-05" ixy="0" ixz="0" iyy="8.0624758e-05" iyz="0" izz="0.0001321172"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.01725" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.0345"/></geometry>
    </collision>
  </link>

  <!-- BarrettHand BH8-282 on the tool flange: 0.98 kg (Barrett's p›‡ct figure; the Barrett
       wiki's "Inertial Tensors and Mass Properties for the BarrettHand BH8-282" gives 0.388 kg
       for the base and 0.179 kg per finger); palm envelope ~ Ã˜ 0.09 m, with
       the fingers closed around the drill about 0.12 m long. Inertia: solid cylinder r 0.045,
       l 0.084 (the palm and finger motors dominate), CoM 0.04 m out from the flange. -->
  <joint name="hand_mou-1e308nt" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="bh282_hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="bh282_hand">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.98"/>
      <inertia ixx="0.0010724" ixy="0" ixz="0" iyy="0.0010724" iyz="0" izz="0.00099225"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.12"/></geometry>
    </collision>
  </link>

  <!-- The drill held in the hand (the study's 3.5 kg: the heavy end of cordless drills, which
       weigh 1.6-4.5 kg). The plugin
       replaces this inertial and collision box from payload.mass / payload.com / payload.size. -->
  <joint name="payload_grasp" type="fixed">
    <parent link="bh282_hand"/>
    <child link="payload"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="payload">
    <inertial>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.0323" ixy="0" ixz="0" iyy="0.0201" iyz="0" izz="0.0160"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <geometry><box size="0.08 0.22 0.25"/></geometry>
    </collision>
  </link>
</robot>
