<?xml version="1.0"?>
<!-- fuzz finding (fuzz_urdf): a box with a zero side passed the size check (first side only)
     and aborted in Simbody's DecorativeBrick assertion. Now an InputError naming the visual. -->
<robot name="zero_side">
  <link name="base">
    <inertial><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><box size="0.2 0.0 0.3"/></geometry></visual>
  </link>
</robot>
