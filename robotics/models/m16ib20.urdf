<?xml version="1.0"?>
<!--
  FANUC M-16iB/20-class 6-axis robot, as used by the ocp project for the examples of Zhao (2018),
  Chapters 5 and 6.

  Kinematics (joint origins, axes, position and velocity limits): copied from the ROS-Industrial
  `fanuc` repository, fanuc_m16ib_support/urdf/m16ib20_macro.xacro (every joint has rpy = 0).
  Effort limits: the scaled motor torque limits |R tau_m| of the thesis's Table 5.2 (N m).

  ESTIMATES, NOT FANUC DATA: the <inertial> tags below (masses, centres of mass, inertias) are
  the ocp project's estimates, anchored on the published link masses of a robot of the same class
  (Kawasaki RS020N); FANUC publishes no inertial data. The 10 kg payload of Chapter 5 is the
  link `payload`, fixed to the flange; drop that link for the bare robot.
  The gear ratios and rotor inertias (also estimates) are in m16ib20_drives.toml beside this file.
-->
<robot name="fanuc_m16ib20">
  <link name="base_link"/>
  <link name="link_1">
    <inertial>
      <origin xyz="0.05 0 -0.10" rpy="0 0 0"/>
      <mass value="90"/>
      <inertia ixx="3.0" ixy="0" ixz="0" iyy="3.0" iyz="0" izz="2.5"/>
    </inertial>
  </link>
  <link name="link_2">
    <inertial>
      <origin xyz="0 0 0.33" rpy="0 0 0"/>
      <mass value="35"/>
      <inertia ixx="2.5" ixy="0" ixz="0" iyy="2.4" iyz="0" izz="0.20"/>
    </inertial>
  </link>
  <link name="link_3">
    <inertial>
      <origin xyz="-0.06 0 0.07" rpy="0 0 0"/>
      <mass value="25"/>
      <inertia ixx="0.32" ixy="0" ixz="0" iyy="0.44" iyz="0" izz="0.39"/>
    </inertial>
  </link>
  <link name="link_4">
    <inertial>
      <origin xyz="0.35 0 0" rpy="0 0 0"/>
      <mass value="17"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.72" iyz="0" izz="0.72"/>
    </inertial>
  </link>
  <link name="link_5">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="2.7"/>
      <inertia ixx="0.0075" ixy="0" ixz="0" iyy="0.0049" iyz="0" izz="0.0075"/>
    </inertial>
  </link>
  <link name="link_6">
    <inertial>
      <origin xyz="-0.01 0 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="7.5e-4" ixy="0" ixz="0" iyy="4.2e-4" iyz="0" izz="4.2e-4"/>
    </inertial>
  </link>
  <link name="flange"/>
  <link name="tool0"/>
  <link name="payload">
    <inertial>
      <origin xyz="0.10 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>

  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0.525" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="1396.5" velocity="2.8798"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <origin xyz="0.150 0 0" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="2.7925" effort="1402.3" velocity="2.8798"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <origin xyz="0 0 0.770" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="link_3"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.9671" upper="5.0615" effort="382.7" velocity="3.0543"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <origin xyz="0 0 0.100" rpy="0 0 0"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3.4907" upper="3.4907" effort="45.2" velocity="6.1087"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <origin xyz="0.740 0 0" rpy="0 0 0"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.4435" upper="2.4435" effort="44.6" velocity="5.9341"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <origin xyz="0.100 0 0" rpy="0 0 0"/>
    <parent link="link_5"/>
    <child link="link_6"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-7.8540" upper="7.8540" effort="32.5" velocity="9.0757"/>
  </joint>
  <joint name="joint_6-flange" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="link_6"/>
    <child link="flange"/>
  </joint>
  <joint name="flange-tool0" type="fixed">
    <origin xyz="0 0 0" rpy="3.141592653589793 -1.5707963267948966 0"/>
    <parent link="flange"/>
    <child link="tool0"/>
  </joint>
  <joint name="flange-payload" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="flange"/>
    <child link="payload"/>
  </joint>
</robot>
