<?xml version="1.0"?>
<!-- a cycle: every link has one parent, but ring_a_link and ring_b_link are each other's
     parent, so they are not reachable from the root base_link -->
<robot name="bad_cycle">
  <link name="base_link"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="ring_a_link"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="ring_b_link"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="ring_ab_joint" type="fixed">
    <parent link="ring_a_link"/>
    <child link="ring_b_link"/>
  </joint>
  <joint name="ring_ba_joint" type="fixed">
    <parent link="ring_b_link"/>
    <child link="ring_a_link"/>
  </joint>
</robot>
