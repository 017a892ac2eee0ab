<?xml version="1.0"?>
<!-- fuzz finding (fuzz_urdf): urdfdom logs a number it cannot parse with the text as a printf
     format, so "%n" wrote through a garbage pointer (SEGV in vsnprintf). Now an InputError. -->
<robot name="percent">
  <link name="base_link">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="upper_link">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="shoulder_joint" type="revolute">
    <parent link="base_link"/><child link="upper_link"/>
    <origin xyz="0 n%n 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
