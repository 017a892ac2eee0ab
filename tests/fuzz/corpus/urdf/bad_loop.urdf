<?xml version="1.0"?>
<!-- a kinematic loop: tip_link is the child of two joints -->
<robot name="bad_loop">
  <link name="base_link"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="left_link"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="tip_link"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="left_joint" type="fixed">
    <parent link="base_link"/>
    <child link="left_link"/>
  </joint>
  <joint name="tip_from_base_joint" type="fixed">
    <parent link="base_link"/>
    <child link="tip_link"/>
  </joint>
  <joint name="tip_from_left_joint" type="fixed">
    <parent link="left_link"/>
    <child link="tip_link"/>
  </joint>
</robot>
