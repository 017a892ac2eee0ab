<?xml version="1.0"?>
<!-- the same check for a cylinder's second dimension (its length): found with the box above -->
<robot name="zero_length">
  <link name="base">
    <inertial><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><cylinder radius="0.1" length="0"/></geometry></collision>
  </link>
</robot>
