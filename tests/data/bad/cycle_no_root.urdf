<?xml version="1.0"?>
<!-- a cycle through every link: no link is without a parent, so there is no root -->
<robot name="bad_cycle_no_root">
  <link name="ring_a_link"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="ring_b_link"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="ring_c_link"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="ring_ab_joint" type="fixed">
    <parent link="ring_a_link"/>
    <child link="ring_b_link"/>
  </joint>
  <joint name="ring_bc_joint" type="fixed">
    <parent link="ring_b_link"/>
    <child link="ring_c_link"/>
  </joint>
  <joint name="ring_ca_joint" type="fixed">
    <parent link="ring_c_link"/>
    <child link="ring_a_link"/>
  </joint>
</robot>
