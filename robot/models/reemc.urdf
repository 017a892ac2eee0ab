<?xml version="1.0"?>
<!--
  duet: REEM-C humanoid model (robot "reemc"), written for duet's Simbody co-simulation.

  Provenance. The kinematic, inertial and limit numbers in this file are facts read off the
  public REEM-C robot description (robot reemc_full_ft_hey5, head v0, leg v0), as docs/model.md
  lists them with their sources. Sections used:
    section 1 (actuated joints, kinematic tree)   - joint names, parents, origins, axes;
    section 2 (joint limits and dynamics)         - hard position limits, effort, velocity (URDF
                                                    values, not the controller overrides),
                                                    damping/friction (knees: the first <dynamics>, 0.1 / 0);
    section 3 (link inertials, small frames)      - masses, COMs, inertia tensors, frame poses;
    section 4 (mass totals)                       - 68.62625 kg total, whole-body COM;
    section 5 (sensor and tool frames)            - sole, F/T, tool, palm, grasp, IMU frames;
    section 6 (foot and sole)                     - sole contact box;
    section 7 (Hey5 hand)                         - lumped hand mass / COM / inertia.
  No file or text of the original description was copied; this is duet's own file written
  from those numbers. Angles are in radians (converted from the degrees in the facts).

  Geometry is duet's own: boxes and cylinders only, no meshes. Visuals are coarse shells
  between the joints. The only collision elements are the two sole contact boxes.

  Each Hey5 hand is lumped into ONE rigid body, hand_<side>_palm_link (facts section 7, the
  "finger links as point masses" variant: 0.932 kg hand + 0.0001 kg hand tool link); the
  36 finger/motor joints per hand are not modelled.

  Token masses: the sensor/camera frames of the description carry small masses (sonars, foot
  lasers, IMU, cameras, soles); they are kept so that the links above sum to exactly
  68.62625 kg (facts section 4). The stereo and back camera token masses are lumped into
  duet-named links (stereo_camera_link, back_camera_link) with the same total mass and COM.
  Where the facts give a zero inertia for a massive frame, duet gives a small physical one
  (noted per link).

  Mass models: the file as a whole is duet's "paper" mass model (76.0 kg, see
  torso_payload_link); `duet model` with the option mass-model urdf drops torso_payload_link
  (68.62625 kg). (The option is written with two leading hyphens on the command line; an XML
  comment cannot contain a double hyphen, so it is spelled out here.)

  Conventions: joint origin = pose of the child frame in the parent frame, R = Rz(yaw) Ry(pitch) Rx(roll);
  every revolute joint turns about its local z axis. Zero pose: base_link at the origin,
  x forward, y left, z up; the sole frames are then 0.86053 m below base_link.
  Checked by scripts/check_reemc_urdf.py.
-->
<robot name="reemc">

  <material name="reemc_white"><color rgba="0.9 0.9 0.9 1"/></material>
  <material name="reemc_grey"><color rgba="0.35 0.35 0.38 1"/></material>
  <material name="reemc_dark"><color rgba="0.15 0.15 0.17 1"/></material>

  <!-- ============================ pelvis ============================ -->
  <link name="base_link">
    <inertial>
      <origin xyz="-0.01209 -0.00442 0.02145" rpy="0 0 0"/>
      <mass value="12.3221"/>
      <inertia ixx="0.03408839175" ixy="8.98087e-6" ixz="0.00238269732" iyy="0.03351929137" iyz="0.00049460232" izz="0.04506059363"/>
    </inertial>
    <visual>
      <origin xyz="-0.01 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.2 0.27 0.18"/></geometry>
      <material name="reemc_white"/>
    </visual>
  </link>

  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="0 0 0" rpy="3.1415926536 0 0"/>
  </joint>
  <!-- IMU (base_imu) at the base_link origin, z down -->
  <link name="imu_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>

  <!-- ============================ right leg ============================ -->
  <joint name="leg_right_1_joint" type="revolute">
    <parent link="base_link"/>
    <child link="leg_right_1_link"/>
    <origin xyz="0 -0.075 -0.14353" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987756" upper="0.7853981634" effort="42.7" velocity="2.35"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="leg_right_1_link">
    <inertial>
      <origin xyz="-0.02571 0 0.02557" rpy="0 0 0"/>
      <mass value="1.02901"/>
      <inertia ixx="0.00132187534" ixy="1.514e-8" ixz="0.00040022268" iyy="0.0018528617" iyz="5.0713e-7" izz="0.00084231334"/>
    </inertial>
    <visual>
      <origin xyz="-0.02 0 0.02676" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.05353"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="leg_right_2_joint" type="revolute">
    <parent link="leg_right_1_link"/>
    <child link="leg_right_2_link"/>
    <origin xyz="0 0 0" rpy="0 1.5707963268 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987756" upper="0.2617993878" effort="64" velocity="2.27"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="leg_right_2_link">
    <inertial>
      <origin xyz="0.00057 -0.00881 -0.01125" rpy="0 0 0"/>
      <mass value="0.69621"/>
      <inertia ixx="0.0008416476" ixy="-2.68743e-6" ixz="6.67199e-6" iyy="0.00039794844" iyz="2.668971e-5" izz="0.00084196694"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="leg_right_3_joint" type="revolute">
    <parent link="leg_right_2_link"/>
    <child link="leg_right_3_link"/>
    <origin xyz="0 0 0" rpy="-1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.745329252" upper="0.7853981634" effort="55.7" velocity="3.64"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="leg_right_3_link">
    <inertial>
      <origin xyz="0.14784 -0.01646 -0.01793" rpy="0 0 0"/>
      <mass value="3.97852"/>
      <inertia ixx="0.00507885174" ixy="-0.00034076421" ixz="-0.00225952731" iyy="0.02850097402" iyz="3.047874e-5" izz="0.02632392239"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.11 0.1"/></geometry>
      <material name="reemc_white"/>
    </visual>
  </link>
  <joint name="leg_right_4_joint" type="revolute">
    <parent link="leg_right_3_link"/>
    <child link="leg_right_4_link"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.617993878" effort="138.3" velocity="3.225"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="leg_right_4_link">
    <inertial>
      <origin xyz="0.14618 -0.0022 -0.02189" rpy="0 0 0"/>
      <mass value="2.86055"/>
      <inertia ixx="0.00361006492" ixy="0.00012218208" ixz="0.00160208242" iyy="0.02470649045" iyz="8.129755e-5" izz="0.02272322206"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.1 0.09"/></geometry>
      <material name="reemc_white"/>
    </visual>
  </link>
  <joint name="leg_right_5_joint" type="revolute">
    <parent link="leg_right_4_link"/>
    <child link="leg_right_5_link"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.308996939" upper="0.7853981634" effort="80.9" velocity="2.44"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="leg_right_5_link">
    <inertial>
      <origin xyz="-0.00028 0.01119 -0.00859" rpy="0 0 0"/>
      <mass value="0.68213"/>
      <inertia ixx="0.00082035023" ixy="4.8534e-7" ixz="2.26301e-6" iyy="0.00082074105" iyz="-2.892247e-5" izz="0.00037614067"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.08"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="leg_right_6_joint" type="revolute">
    <parent link="leg_right_5_link"/>
    <child link="leg_right_6_link"/>
    <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993878" upper="0.5235987756" effort="64" velocity="2.27"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="leg_right_6_link">
    <inertial>
      <origin xyz="0.06111 -0.00336 -0.00497" rpy="0 0 0"/>
      <mass value="2.00843"/>
      <inertia ixx="0.00366502559" ixy="0.00020479295" ixz="0.00112439297" iyy="0.00532618026" iyz="0.00012133755" izz="0.00353091463"/>
    </inertial>
    <visual>
      <origin xyz="0.03197 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.11 0.09 0.12"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="right_sole_joint" type="fixed">
    <parent link="leg_right_6_link"/>
    <child link="right_sole_link"/>
    <origin xyz="0.117 0 0" rpy="0 -1.5707963268 0"/>
  </joint>
  <!-- sole frame: 0.117 m below the ankle axes, axes = base axes at the zero pose; the ankle
       F/T sensor (right_ankle_ft) reports in this frame. Contact box 0.210 x 0.14 x 0.03 m
       (facts section 6). duet's choice: its bottom face lies exactly in the sole plane (z = 0);
       the description's box sits 2 mm higher (centre z 0.017 instead of 0.015). -->
  <link name="right_sole_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/>
    </inertial>
    <visual>
      <origin xyz="0.025 -0.01 0.015" rpy="0 0 0"/>
      <geometry><box size="0.21 0.14 0.03"/></geometry>
      <material name="reemc_dark"/>
    </visual>
    <collision name="sole_contact">
      <origin xyz="0.025 -0.01 0.015" rpy="0 0 0"/>
      <geometry><box size="0.21 0.14 0.03"/></geometry>
    </collision>
  </link>
  <joint name="right_laser_joint" type="fixed">
    <parent link="right_sole_link"/>
    <child link="right_laser_link"/>
    <origin xyz="0.085 -0.01 0.073" rpy="0 0 -0.5235987756"/>
  </joint>
  <!-- foot laser (token mass, inertia as in the facts) -->
  <link name="right_laser_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="3.72e-5" ixy="4.99e-8" ixz="1.1e-5" iyy="4.24e-5" iyz="-9.82e-9" izz="4.17e-5"/>
    </inertial>
  </link>

  <!-- ============================ left leg ============================ -->
  <joint name="leg_left_1_joint" type="revolute">
    <parent link="base_link"/>
    <child link="leg_left_1_link"/>
    <origin xyz="0 0.075 -0.14353" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981634" upper="0.5235987756" effort="42.7" velocity="2.35"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="leg_left_1_link">
    <inertial>
      <origin xyz="-0.02571 0 0.02557" rpy="0 0 0"/>
      <mass value="1.02901"/>
      <inertia ixx="0.00132187534" ixy="1.514e-8" ixz="0.00040022268" iyy="0.0018528617" iyz="5.0713e-7" izz="0.00084231334"/>
    </inertial>
    <visual>
      <origin xyz="-0.02 0 0.02676" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.05353"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="leg_left_2_joint" type="revolute">
    <parent link="leg_left_1_link"/>
    <child link="leg_left_2_link"/>
    <origin xyz="0 0 0" rpy="0 1.5707963268 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993878" upper="0.5235987756" effort="64" velocity="2.27"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="leg_left_2_link">
    <inertial>
      <origin xyz="0.00057 0.00881 -0.01125" rpy="0 0 0"/>
      <mass value="0.69621"/>
      <inertia ixx="0.0008416476" ixy="-2.68743e-6" ixz="6.67199e-6" iyy="0.00039794844" iyz="2.668971e-5" izz="0.00084196694"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="leg_left_3_joint" type="revolute">
    <parent link="leg_left_2_link"/>
    <child link="leg_left_3_link"/>
    <origin xyz="0 0 0" rpy="-1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.745329252" upper="0.7853981634" effort="55.7" velocity="3.64"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="leg_left_3_link">
    <inertial>
      <origin xyz="0.14784 -0.01646 0.01793" rpy="0 0 0"/>
      <mass value="3.97852"/>
      <inertia ixx="0.00507885174" ixy="-0.00034076421" ixz="-0.00225952731" iyy="0.02850097402" iyz="3.047874e-5" izz="0.02632392239"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.11 0.1"/></geometry>
      <material name="reemc_white"/>
    </visual>
  </link>
  <joint name="leg_left_4_joint" type="revolute">
    <parent link="leg_left_3_link"/>
    <child link="leg_left_4_link"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.617993878" effort="138.3" velocity="3.225"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="leg_left_4_link">
    <inertial>
      <origin xyz="0.14618 -0.0022 0.02189" rpy="0 0 0"/>
      <mass value="2.86055"/>
      <inertia ixx="0.00361006492" ixy="0.00012218208" ixz="0.00160208242" iyy="0.02470649045" iyz="8.129755e-5" izz="0.02272322206"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.1 0.09"/></geometry>
      <material name="reemc_white"/>
    </visual>
  </link>
  <joint name="leg_left_5_joint" type="revolute">
    <parent link="leg_left_4_link"/>
    <child link="leg_left_5_link"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.308996939" upper="0.7853981634" effort="80.9" velocity="2.44"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="leg_left_5_link">
    <inertial>
      <origin xyz="-0.00028 0.01119 0.00859" rpy="0 0 0"/>
      <mass value="0.68213"/>
      <inertia ixx="0.00082035023" ixy="4.8534e-7" ixz="2.26301e-6" iyy="0.00082074105" iyz="-2.892247e-5" izz="0.00037614067"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.08"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="leg_left_6_joint" type="revolute">
    <parent link="leg_left_5_link"/>
    <child link="leg_left_6_link"/>
    <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987756" upper="0.2617993878" effort="64" velocity="2.27"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="leg_left_6_link">
    <inertial>
      <origin xyz="0.06111 0.00336 -0.00497" rpy="0 0 0"/>
      <mass value="2.00843"/>
      <inertia ixx="0.00366502559" ixy="0.00020479295" ixz="0.00112439297" iyy="0.00532618026" iyz="0.00012133755" izz="0.00353091463"/>
    </inertial>
    <visual>
      <origin xyz="0.03197 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.11 0.09 0.12"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="left_sole_joint" type="fixed">
    <parent link="leg_left_6_link"/>
    <child link="left_sole_link"/>
    <origin xyz="0.117 0 0" rpy="0 -1.5707963268 0"/>
  </joint>
  <!-- sole frame: 0.117 m below the ankle axes, axes = base axes at the zero pose; the ankle
       F/T sensor (left_ankle_ft) reports in this frame. Contact box 0.210 x 0.14 x 0.03 m
       (facts section 6). duet's choice: its bottom face lies exactly in the sole plane (z = 0);
       the description's box sits 2 mm higher (centre z 0.017 instead of 0.015). -->
  <link name="left_sole_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/>
    </inertial>
    <visual>
      <origin xyz="0.025 0.01 0.015" rpy="0 0 0"/>
      <geometry><box size="0.21 0.14 0.03"/></geometry>
      <material name="reemc_dark"/>
    </visual>
    <collision name="sole_contact">
      <origin xyz="0.025 0.01 0.015" rpy="0 0 0"/>
      <geometry><box size="0.21 0.14 0.03"/></geometry>
    </collision>
  </link>
  <joint name="left_laser_joint" type="fixed">
    <parent link="left_sole_link"/>
    <child link="left_laser_link"/>
    <origin xyz="0.085 0.01 0.073" rpy="0 0 0.5235987756"/>
  </joint>
  <!-- foot laser (token mass, inertia as in the facts) -->
  <link name="left_laser_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="3.72e-5" ixy="4.99e-8" ixz="1.1e-5" iyy="4.24e-5" iyz="-9.82e-9" izz="4.17e-5"/>
    </inertial>
  </link>

  <!-- ============================ torso ============================ -->
  <joint name="torso_1_joint" type="revolute">
    <parent link="base_link"/>
    <child link="torso_1_link"/>
    <origin xyz="0 0 0.14353" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.308996939" upper="1.308996939" effort="78" velocity="5.4"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="torso_1_link">
    <inertial>
      <origin xyz="-0.00011 -2e-5 -0.00669" rpy="0 0 0"/>
      <mass value="1.58341"/>
      <inertia ixx="0.0036591855" ixy="3.6753e-7" ixz="2.97759e-6" iyy="0.00115955355" iyz="2.4742e-7" izz="0.00360440105"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.00853" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.07"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="torso_2_joint" type="revolute">
    <parent link="torso_1_link"/>
    <child link="torso_2_link"/>
    <origin xyz="0 0 0" rpy="-1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993878" upper="0.7853981634" effort="78" velocity="5.4"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="torso_2_link">
    <inertial>
      <origin xyz="-0.01816 -0.17956 -0.00103" rpy="0 0 0"/>
      <mass value="11.18103"/>
      <inertia ixx="0.159836691" ixy="-0.00377573015" ixz="0.00094280162" iyy="0.08484637595" iyz="0.00020220508" izz="0.13253975464"/>
    </inertial>
    <visual>
      <origin xyz="-0.02 -0.18647 0" rpy="0 0 0"/>
      <geometry><box size="0.26 0.32 0.34"/></geometry>
      <material name="reemc_white"/>
    </visual>
  </link>
  <joint name="torso_sonar_01_joint" type="fixed">
    <parent link="torso_2_link"/>
    <child link="torso_sonar_01_link"/>
    <origin xyz="0.1 -0.029 0" rpy="0 0 0.3490658504"/>
  </joint>
  <!-- sonar (token mass, inertia as in the facts) -->
  <link name="torso_sonar_01_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="torso_sonar_02_joint" type="fixed">
    <parent link="torso_2_link"/>
    <child link="torso_sonar_02_link"/>
    <origin xyz="0.15 -0.18 0" rpy="0 0 0"/>
  </joint>
  <!-- sonar (token mass, inertia as in the facts) -->
  <link name="torso_sonar_02_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="torso_sonar_04_joint" type="fixed">
    <parent link="torso_2_link"/>
    <child link="torso_sonar_04_link"/>
    <origin xyz="-0.17 -0.029 0" rpy="0 3.1415926536 0"/>
  </joint>
  <!-- sonar (token mass, inertia as in the facts) -->
  <link name="torso_sonar_04_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="back_camera_joint" type="fixed">
    <parent link="torso_2_link"/>
    <child link="back_camera_link"/>
    <origin xyz="-0.128 -0.317 0" rpy="-1.5707963268 0 3.1415926536"/>
  </joint>
  <!-- back camera: duet lumps back_camera_link 0.05 + back_camera_optical_frame 0.05 + Gazebo back camera 0.1 kg
       (all at this point) into one 0.2 kg link; inertia of a 5 cm uniform cube (duet's choice) -->
  <link name="back_camera_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="8.33333333333e-5" ixy="0" ixz="0" iyy="8.33333333333e-5" iyz="0" izz="8.33333333333e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.05"/></geometry>
      <material name="reemc_dark"/>
    </visual>
  </link>
  <!-- Mass model "paper": REEM-C's published mass is 76 kg (the study), but the description's inertials
       sum to 68.63 kg (68.62625 kg). duet assumes the difference (7.37375 kg) is the battery pack and
       covers in the chest, lumped as one uniform solid box at the chest's (torso_2_link's) COM:
       0.30 m (torso_2 x, forward) x 0.20 m (torso_2 y, vertical at the zero pose) x 0.25 m (torso_2 z, lateral).
       `duet model` with the option mass-model urdf (two leading hyphens) excludes this link and its fixed joint. -->
  <joint name="torso_payload_joint" type="fixed">
    <parent link="torso_2_link"/>
    <child link="torso_payload_link"/>
    <origin xyz="-0.01816 -0.17956 -0.00103" rpy="0 0 0"/>
  </joint>
  <link name="torso_payload_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="7.37375"/>
      <inertia ixx="0.0629841145833" ixy="0" ixz="0" iyy="0.0937080729167" iyz="0" izz="0.0798822916667"/>
    </inertial>
  </link>

  <!-- ============================ head ============================ -->
  <joint name="head_1_joint" type="revolute">
    <parent link="torso_2_link"/>
    <child link="head_1_link"/>
    <origin xyz="0 -0.42316 0" rpy="1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.308996939" upper="1.308996939" effort="3.4" velocity="3"/>
    <dynamics damping="0.5" friction="1"/>
  </joint>
  <link name="head_1_link">
    <inertial>
      <origin xyz="0.01819 0.00248 -0.00517" rpy="0 0 0"/>
      <mass value="1.11967"/>
      <inertia ixx="0.00111370229" ixy="3.992198e-5" ixz="-0.00012464155" iyy="0.00111361487" iyz="1.943162e-5" izz="0.00114794061"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 -0.03169" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.07"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="head_2_joint" type="revolute">
    <parent link="head_1_link"/>
    <child link="head_2_link"/>
    <origin xyz="0.0445 0 0" rpy="-1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993878" upper="0.7853981634" effort="3.26" velocity="3"/>
    <dynamics damping="0.5" friction="1"/>
  </joint>
  <link name="head_2_link">
    <inertial>
      <origin xyz="0.01183 -0.08098 0.00104" rpy="0 0 0"/>
      <mass value="1.63134"/>
      <inertia ixx="0.00640199093" ixy="0.00012197067" ixz="-8.97011e-6" iyy="0.00676228591" iyz="-5.52329e-5" izz="0.00614192438"/>
    </inertial>
    <visual>
      <origin xyz="0.0055 -0.11081 0" rpy="0 0 0"/>
      <geometry><box size="0.19 0.205 0.2"/></geometry>
      <material name="reemc_white"/>
    </visual>
  </link>
  <joint name="head_sonar_03_joint" type="fixed">
    <parent link="head_2_link"/>
    <child link="head_sonar_03_link"/>
    <origin xyz="0.11 -0.195 0" rpy="1.5699934753 0 0"/>
  </joint>
  <!-- sonar (token mass, inertia as in the facts) -->
  <link name="head_sonar_03_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="stereo_joint" type="fixed">
    <parent link="head_2_link"/>
    <child link="stereo_link"/>
    <origin xyz="0.08203 -0.0935 0.0365" rpy="1.5629248919 -0.0085590946518 -0.020130627593"/>
  </joint>
  <!-- stereo head frame (head v0); 0.01 kg token mass, duet gives it a 1e-6 inertia (facts: zero) -->
  <link name="stereo_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <!-- stereo_camera_link (duet's naming): lumps stereo_optical_frame 0.01 + camera_optical_frame 0.01 (both at the
       stereo_link origin) + the two Gazebo stereo cameras 0.1 kg each (at y 0 and y -0.073 in stereo_link) into
       0.22 kg; link origin at the cameras' midpoint, COM offset so that the lumped COM is exact. Inertia: a
       uniform 0.03 x 0.11 x 0.03 m bar (duet's choice). -->
  <joint name="stereo_camera_joint" type="fixed">
    <parent link="stereo_link"/>
    <child link="stereo_camera_link"/>
    <origin xyz="0 -0.0365 0" rpy="0 0 0"/>
  </joint>
  <link name="stereo_camera_link">
    <inertial>
      <origin xyz="0 0.00331818181818 0" rpy="0 0 0"/>
      <mass value="0.22"/>
      <inertia ixx="0.000238333333333" ixy="0" ixz="0" iyy="3.3e-5" iyz="0" izz="0.000238333333333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.11 0.03"/></geometry>
      <material name="reemc_dark"/>
    </visual>
  </link>

  <!-- ============================ right arm ============================ -->
  <joint name="arm_right_1_joint" type="revolute">
    <parent link="torso_2_link"/>
    <child link="arm_right_1_link"/>
    <origin xyz="0 -0.31827 0" rpy="-2.8797932658 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981634" upper="3.1415926536" effort="44.64" velocity="2.7"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_right_1_link">
    <inertial>
      <origin xyz="0.00701 -0.00011 0.18627" rpy="0 0 0"/>
      <mass value="1.53614"/>
      <inertia ixx="0.00327313329" ixy="-4.60054e-6" ixz="-0.00025121368" iyy="0.00316047802" iyz="3.13158e-6" izz="0.00157642528"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.09"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="arm_right_2_joint" type="revolute">
    <parent link="arm_right_1_link"/>
    <child link="arm_right_2_link"/>
    <origin xyz="0 0 0.21749" rpy="-1.5707963268 -1.308996939 1.5707963268"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993878" upper="2.0943951024" effort="22.32" velocity="3.66"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_right_2_link">
    <inertial>
      <origin xyz="0.01435 -0.06294 0.01039" rpy="0 0 0"/>
      <mass value="1.60393"/>
      <inertia ixx="0.0046195621" ixy="-0.00056769245" ixz="0.00018376961" iyy="0.00185384237" iyz="-0.00078286958" izz="0.0049356022"/>
    </inertial>
    <visual>
      <origin xyz="0.02 -0.07 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.05" length="0.16"/></geometry>
      <material name="reemc_white"/>
    </visual>
  </link>
  <joint name="arm_right_3_joint" type="revolute">
    <parent link="arm_right_2_link"/>
    <child link="arm_right_3_link"/>
    <origin xyz="0.02 -0.142 0" rpy="1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.3561944902" upper="2.7488935719" effort="17.86" velocity="4.58"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_right_3_link">
    <inertial>
      <origin xyz="0.00606 -0.0113 0.05748" rpy="0 0 0"/>
      <mass value="1.64293"/>
      <inertia ixx="0.00372686652" ixy="-8.722874e-5" ixz="-0.00028800176" iyy="0.00344463026" iyz="0.00042776588" izz="0.00192229026"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.03351" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.07"/></geometry>
      <material name="reemc_white"/>
    </visual>
  </link>
  <joint name="arm_right_4_joint" type="revolute">
    <parent link="arm_right_3_link"/>
    <child link="arm_right_4_link"/>
    <origin xyz="0 -0.02 0.088" rpy="0 1.5707963268 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.2689280276" effort="17.86" velocity="4.58"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_right_4_link">
    <inertial>
      <origin xyz="-0.04129 0.0118 -0.01387" rpy="0 0 0"/>
      <mass value="1.20222"/>
      <inertia ixx="0.00156355749" ixy="-0.000353141" ixz="0.00053402452" iyy="0.00277186194" iyz="-0.00015541973" izz="0.00307369106"/>
    </inertial>
    <visual>
      <origin xyz="-0.03551 0.01 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.08 0.08"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="arm_right_5_joint" type="revolute">
    <parent link="arm_right_4_link"/>
    <child link="arm_right_5_link"/>
    <origin xyz="-0.088 0.02 0" rpy="0 -1.5707963268 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951024" upper="2.0943951024" effort="3" velocity="1.95"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_right_5_link">
    <inertial>
      <origin xyz="-0.00044 0.00012 0.07445" rpy="0 0 0"/>
      <mass value="1.21524"/>
      <inertia ixx="0.00193499547" ixy="-2.7528e-7" ixz="-1.268153e-5" iyy="0.00177767506" iyz="-4.66638e-6" izz="0.00057101196"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.06001" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.125"/></geometry>
      <material name="reemc_white"/>
    </visual>
  </link>
  <joint name="arm_right_6_joint" type="revolute">
    <parent link="arm_right_5_link"/>
    <child link="arm_right_6_link"/>
    <origin xyz="0 0 0.15" rpy="-1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.4137166941" upper="1.4137166941" effort="6.6" velocity="1.76"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_right_6_link">
    <inertial>
      <origin xyz="-5e-5 -0.00252 7e-5" rpy="0 0 0"/>
      <mass value="0.41597"/>
      <inertia ixx="0.00020339659" ixy="-7.1703e-7" ixz="-6.654e-8" iyy="0.00015240261" iyz="1.4315e-7" izz="0.0001671881"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="3.1415926536 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="arm_right_7_joint" type="revolute">
    <parent link="arm_right_6_link"/>
    <child link="arm_right_7_link"/>
    <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951024" upper="2.0943951024" effort="6.6" velocity="1.76"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_right_7_link">
    <inertial>
      <origin xyz="-4e-5 0 -0.02887" rpy="0 0 0"/>
      <mass value="0.06697"/>
      <inertia ixx="1.23718e-5" ixy="2e-11" ixz="2.403e-8" iyy="1.242132e-5" iyz="1e-11" izz="5.9514e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02425" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.0435"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="arm_right_tool_joint" type="fixed">
    <parent link="arm_right_7_link"/>
    <child link="arm_right_tool_link"/>
    <origin xyz="0 0 0.046" rpy="1.5707963268 -1.5707963268 0"/>
  </joint>
  <!-- arm tool frame, 0.046 m beyond the wrist centre; 0.1 kg (facts: zero inertia; duet: solid sphere r 0.02 m) -->
  <link name="arm_right_tool_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.6e-5" ixy="0" ixz="0" iyy="1.6e-5" iyz="0" izz="1.6e-5"/>
    </inertial>
  </link>
  <joint name="wrist_right_ft_joint" type="fixed">
    <parent link="arm_right_tool_link"/>
    <child link="wrist_right_ft_link"/>
    <origin xyz="0.00785 0 0" rpy="1.5707963268 0 1.5707963268"/>
  </joint>
  <!-- wrist F/T sensor frame (right_wrist_ft), z distal along the forearm. 0.1 kg; facts give zero inertia,
       duet uses a solid cylinder r 0.0225 m, 0.0157 m thick, about this frame's z -->
  <link name="wrist_right_ft_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.47103333333e-5" ixy="0" ixz="0" iyy="1.47103333333e-5" iyz="0" izz="2.53125e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0225" length="0.0157"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="wrist_right_ft_tool_joint" type="fixed">
    <parent link="wrist_right_ft_link"/>
    <child link="wrist_right_ft_tool_link"/>
    <origin xyz="0 0 0.012725" rpy="-1.5707963268 -1.5707963268 0"/>
  </joint>
  <!-- hand mounting flange, x distal. 0.1 kg; duet: solid cylinder r 0.025 m, 0.00975 m thick, axis = this frame's x -->
  <link name="wrist_right_ft_tool_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="3.125e-5" ixy="0" ixz="0" iyy="1.64171875e-5" iyz="0" izz="1.64171875e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.025" length="0.00975"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="hand_right_palm_joint" type="fixed">
    <parent link="wrist_right_ft_tool_link"/>
    <child link="hand_right_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- Hey5 right hand lumped into one rigid body at the zero (open) finger pose (facts section 7, finger links as
       point masses): 0.932 kg hand + 0.0001 kg hand tool link = 0.9321 kg. Palm frame: fingers along +x -->
  <link name="hand_right_palm_link">
    <inertial>
      <origin xyz="0.08935 0.00223 0.00339" rpy="0 0 0"/>
      <mass value="0.9321"/>
      <inertia ixx="0.00107456" ixy="-0.000170473" ixz="3.74338e-5" iyy="0.00483019" iyz="-4.14364e-5" izz="0.00395837"/>
    </inertial>
    <visual>
      <origin xyz="0.07175 -0.0055 0" rpy="0 0 0"/>
      <geometry><box size="0.1435 0.056 0.09"/></geometry>
      <material name="reemc_dark"/>
    </visual>
    <visual>
      <origin xyz="0.1715 0.0042 0" rpy="0 0 0"/>
      <geometry><box size="0.056 0.02 0.075"/></geometry>
      <material name="reemc_dark"/>
    </visual>
  </link>
  <joint name="hand_right_grasping_frame_joint" type="fixed">
    <parent link="hand_right_palm_link"/>
    <child link="hand_right_grasping_frame"/>
    <origin xyz="0.13 0.02 0" rpy="0 0 0"/>
  </joint>
  <!-- grasping frame (massless leaf frame) -->
  <link name="hand_right_grasping_frame">
  </link>

  <!-- ============================ left arm ============================ -->
  <joint name="arm_left_1_joint" type="revolute">
    <parent link="torso_2_link"/>
    <child link="arm_left_1_link"/>
    <origin xyz="0 -0.31827 0" rpy="2.8797932658 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981634" upper="3.1415926536" effort="44.64" velocity="2.7"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_left_1_link">
    <inertial>
      <origin xyz="0.00701 -0.00011 -0.18627" rpy="0 0 0"/>
      <mass value="1.53614"/>
      <inertia ixx="0.00327313329" ixy="-4.60054e-6" ixz="-0.00025121368" iyy="0.00316047802" iyz="3.13158e-6" izz="0.00157642528"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.09"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="arm_left_2_joint" type="revolute">
    <parent link="arm_left_1_link"/>
    <child link="arm_left_2_link"/>
    <origin xyz="0 0 -0.21749" rpy="1.5707963268 1.308996939 1.5707963268"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993878" upper="2.0943951024" effort="22.32" velocity="3.66"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_left_2_link">
    <inertial>
      <origin xyz="0.01435 -0.06294 -0.01039" rpy="0 0 0"/>
      <mass value="1.60393"/>
      <inertia ixx="0.0046195621" ixy="-0.00056769245" ixz="0.00018376961" iyy="0.00185384237" iyz="-0.00078286958" izz="0.0049356022"/>
    </inertial>
    <visual>
      <origin xyz="0.02 -0.07 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.05" length="0.16"/></geometry>
      <material name="reemc_white"/>
    </visual>
  </link>
  <joint name="arm_left_3_joint" type="revolute">
    <parent link="arm_left_2_link"/>
    <child link="arm_left_3_link"/>
    <origin xyz="0.02 -0.142 0" rpy="-1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.3561944902" upper="2.7488935719" effort="17.86" velocity="4.58"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_left_3_link">
    <inertial>
      <origin xyz="0.00606 -0.0113 -0.05748" rpy="0 0 0"/>
      <mass value="1.64293"/>
      <inertia ixx="0.00372686652" ixy="-8.722874e-5" ixz="-0.00028800176" iyy="0.00344463026" iyz="0.00042776588" izz="0.00192229026"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.03351" rpy="3.1415926536 0 0"/>
      <geometry><cylinder radius="0.045" length="0.07"/></geometry>
      <material name="reemc_white"/>
    </visual>
  </link>
  <joint name="arm_left_4_joint" type="revolute">
    <parent link="arm_left_3_link"/>
    <child link="arm_left_4_link"/>
    <origin xyz="0 -0.02 -0.088" rpy="0 -1.5707963268 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.2689280276" effort="17.86" velocity="4.58"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_left_4_link">
    <inertial>
      <origin xyz="-0.04129 0.0118 0.01387" rpy="0 0 0"/>
      <mass value="1.20222"/>
      <inertia ixx="0.00156355749" ixy="-0.000353141" ixz="0.00053402452" iyy="0.00277186194" iyz="-0.00015541973" izz="0.00307369106"/>
    </inertial>
    <visual>
      <origin xyz="-0.03551 0.01 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.08 0.08"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="arm_left_5_joint" type="revolute">
    <parent link="arm_left_4_link"/>
    <child link="arm_left_5_link"/>
    <origin xyz="-0.088 0.02 0" rpy="0 1.5707963268 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951024" upper="2.0943951024" effort="3" velocity="1.95"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_left_5_link">
    <inertial>
      <origin xyz="-0.00044 0.00012 -0.07445" rpy="0 0 0"/>
      <mass value="1.21524"/>
      <inertia ixx="0.00193499547" ixy="-2.7528e-7" ixz="-1.268153e-5" iyy="0.00177767506" iyz="-4.66638e-6" izz="0.00057101196"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06001" rpy="3.1415926536 0 0"/>
      <geometry><cylinder radius="0.04" length="0.125"/></geometry>
      <material name="reemc_white"/>
    </visual>
  </link>
  <joint name="arm_left_6_joint" type="revolute">
    <parent link="arm_left_5_link"/>
    <child link="arm_left_6_link"/>
    <origin xyz="0 0 -0.15" rpy="1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.4137166941" upper="1.4137166941" effort="6.6" velocity="1.76"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_left_6_link">
    <inertial>
      <origin xyz="-5e-5 -0.00252 -7e-5" rpy="0 0 0"/>
      <mass value="0.41597"/>
      <inertia ixx="0.00020339659" ixy="-7.1703e-7" ixz="-6.654e-8" iyy="0.00015240261" iyz="1.4315e-7" izz="0.0001671881"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="arm_left_7_joint" type="revolute">
    <parent link="arm_left_6_link"/>
    <child link="arm_left_7_link"/>
    <origin xyz="0 0 0" rpy="-1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951024" upper="2.0943951024" effort="6.6" velocity="1.76"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <link name="arm_left_7_link">
    <inertial>
      <origin xyz="-4e-5 0 0.02887" rpy="0 0 0"/>
      <mass value="0.06697"/>
      <inertia ixx="1.23718e-5" ixy="2e-11" ixz="2.403e-8" iyy="1.242132e-5" iyz="1e-11" izz="5.9514e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02425" rpy="3.1415926536 0 0"/>
      <geometry><cylinder radius="0.03" length="0.0435"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="arm_left_tool_joint" type="fixed">
    <parent link="arm_left_7_link"/>
    <child link="arm_left_tool_link"/>
    <origin xyz="0 0 -0.046" rpy="1.5707963268 1.5707963268 0"/>
  </joint>
  <!-- arm tool frame, 0.046 m beyond the wrist centre; 0.1 kg (facts: zero inertia; duet: solid sphere r 0.02 m) -->
  <link name="arm_left_tool_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.6e-5" ixy="0" ixz="0" iyy="1.6e-5" iyz="0" izz="1.6e-5"/>
    </inertial>
  </link>
  <joint name="wrist_left_ft_joint" type="fixed">
    <parent link="arm_left_tool_link"/>
    <child link="wrist_left_ft_link"/>
    <origin xyz="0.00785 0 0" rpy="1.5707963268 0 1.5707963268"/>
  </joint>
  <!-- wrist F/T sensor frame (left_wrist_ft), z distal along the forearm. 0.1 kg; facts give zero inertia,
       duet uses a solid cylinder r 0.0225 m, 0.0157 m thick, about this frame's z -->
  <link name="wrist_left_ft_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.47103333333e-5" ixy="0" ixz="0" iyy="1.47103333333e-5" iyz="0" izz="2.53125e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0225" length="0.0157"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="wrist_left_ft_tool_joint" type="fixed">
    <parent link="wrist_left_ft_link"/>
    <child link="wrist_left_ft_tool_link"/>
    <origin xyz="0 0 0.012725" rpy="-1.5707963268 -1.5707963268 0"/>
  </joint>
  <!-- hand mounting flange, x distal. 0.1 kg; duet: solid cylinder r 0.025 m, 0.00975 m thick, axis = this frame's x -->
  <link name="wrist_left_ft_tool_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="3.125e-5" ixy="0" ixz="0" iyy="1.64171875e-5" iyz="0" izz="1.64171875e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.025" length="0.00975"/></geometry>
      <material name="reemc_grey"/>
    </visual>
  </link>
  <joint name="hand_left_palm_joint" type="fixed">
    <parent link="wrist_left_ft_tool_link"/>
    <child link="hand_left_palm_link"/>
    <origin xyz="0 0 0" rpy="3.1415926536 0 0"/>
  </joint>
  <!-- Hey5 left hand lumped into one rigid body at the zero (open) finger pose (facts section 7, finger links as
       point masses): 0.932 kg hand + 0.0001 kg hand tool link = 0.9321 kg. Palm frame: fingers along +x -->
  <link name="hand_left_palm_link">
    <inertial>
      <origin xyz="0.0893 0.0018 -0.00161" rpy="0 0 0"/>
      <mass value="0.9321"/>
      <inertia ixx="0.00108215" ixy="-0.000155806" ixz="3.44357e-5" iyy="0.00483995" iyz="6.61301e-5" izz="0.00395702"/>
    </inertial>
    <visual>
      <origin xyz="0.07175 -0.0055 0" rpy="0 0 0"/>
      <geometry><box size="0.1435 0.056 0.09"/></geometry>
      <material name="reemc_dark"/>
    </visual>
    <visual>
      <origin xyz="0.1715 0.0042 0" rpy="0 0 0"/>
      <geometry><box size="0.056 0.02 0.075"/></geometry>
      <material name="reemc_dark"/>
    </visual>
  </link>
  <joint name="hand_left_grasping_frame_joint" type="fixed">
    <parent link="hand_left_palm_link"/>
    <child link="hand_left_grasping_frame"/>
    <origin xyz="0.13 0.02 0" rpy="0 0 0"/>
  </joint>
  <!-- grasping frame (massless leaf frame) -->
  <link name="hand_left_grasping_frame">
  </link>

</robot>
