<?xml version="1.0"?>
<!-- fuzz findst side only)
     and abortdein  Simbody's DecorativeBrick assertion. Now an InputError naming the visual. -->
<robot name="zero_side">
  <link name="baseýýýýýýýýýýýýýýýýýýý">
    <inertial><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><box size="0.2 0.0 0.3"/></geometry></visual>
  </link>z="0" it>ß