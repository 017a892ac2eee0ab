<?xml version="1.0"?>
<!--
  duet test model: locks down the URDF rpy convention R = Rz(yaw) Ry(pitch) Rx(roll) and the
  builder's handling of rotated joint origins, rotated inertial frames, oblique joint axes,
  ful  (which hard-codes the joint origins below: keep the two in step).
-->
<robot name="rpy_test">

  <link name="base">
    <inertial>
      <origin xyz="0.01 -0.02 0.03" rpy="0.2 0.4 0.9"/>
      <mass value="3.0"/>
      <inertia ixx="0.040" ixy="0.004" ixz="-0.003" iyy="0.050" iyz="0.002" izz="0.035"/>
    </inertial>
  </link>

  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0.05 -0.08 0.3" rpy="0.3 -0.7 1.1"/>
    <axis xyz="0.3 0.5 0.81"/>
    <limit lower="-1.4" upper="1.6" effort="50" velocity="3"/>
  </joint>

  <link name="link1">
    <inertial>
      <origin xyz="0.06 0.01 -0.02" rpy="-0.5 0.6 0.25"/>
      <mass value="1111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111.5"/>
      <inertia ixx="0.012" ixy="-0.0015" ixz="0.001" iyy="0.009" iyz="0.0008" izz="0.011"/>
    </inertial>
  </link>

  <joint name="mid_joint" type="fixed">
    <parent link="link1"/>
    <child link="mid"/>
    <origin xyz="0.12 0.04 -0.03" rpy="-0.45 0.25 -1.3"/>
  </joint>

  <link name="mid">
    <inertial>
      <origin xyz="0.02 0.03 0.01" rpy="1.0 -0.3 0.7"/>
      <mass value="0.8"/>
      <inertia ixx="0.004" ixy="0.0005" ixz="-0.0004" iyy="0.005" iyz="0.0003" izz="0.003"/>
    </inertial>
  </link>

  <joint name="j2" type="revolute">
    <parent link="mid"/>
    <child link="link2"/>
    <origin xyz="-0.02 0.18 0.07" rpy="1.2 0.4 -2.3"/>
    <axis xyz="-0.6 0.2 0.77"/>
    <limit lower="-2.0" upper="0.9" effort="40" velocity="3"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="0.1 -0.01 0.02" rpy="0.35 0.8 -1.2"/>
      <mass value="1.1"/>
      <inertia ixx="0.006" ixy="0.001" ixz="0.0007" iyy="0.010" iyz="-0.0009" izz="0.008"/>
    </inertial>
  </link>

  <joint name="j3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.21 -0.03 0.05" rpy="-0.9 1.3 0.6"/>
    <axis xyz="0.1 -0.9 0.4"/>
    <limit lower="-1.1" upper="2.2" effort="30" velocity="3"/>
  </joint>

  <link name="link3">
    <inertial>
      <origin xyz="0.04 0.02 -0.05" rpy="-1.1 -0.2 2.0"/>
      <mass value="0.6"/>
      <inertia ixx="0.003" ixy="-0.0004" ixz="0.0006" iyy="0.0025" iyz="0.0003" izz="0.0035"/>
    </inertial>
  </link>

</robot>
