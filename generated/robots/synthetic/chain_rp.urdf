<?xml version="1.0"?>
<!-- Synthetic revolute-prismatic-revolute-prismatic chain, with a fixed tool. Written by make_chains.py (deterministic); do not edit. -->
<robot name="chain_rp">
  <link name="base_link"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="100" velocity="2"/>
  </joint>
  <link name="link_1">
    <inertial>
      <origin xyz="0.015 0 0.125" rpy="0 0 0.2"/>
      <mass value="2.8"/>
      <inertia ixx="0.0160767" ixy="0" ixz="0" iyy="0.0169167" iyz="0" izz="0.00382667"/>
    </inertial>
  </link>
  <joint name="joint_2" type="prismatic">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.1 0 0.15" rpy="0 -0.4 0.2"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.4" effort="500" velocity="0.5"/>
  </joint>
  <link name="link_2">
    <inertial>
      <origin xyz="0.175 0.01 0" rpy="0 0 0"/>
      <mass value="1.9"/>
      <inertia ixx="0.00127237" ixy="0" ixz="0" iyy="0.0198952" iyz="-2.77442e-05" izz="0.0201689"/>
    </inertial>
  </link>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.3 0 0.02" rpy="1.5707963267948966 0 0.3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="100" velocity="2"/>
  </joint>
  <link name="link_3">
    <inertial>
      <origin xyz="0.11 0 0.01" rpy="0 0.3 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.0006396" ixy="0" ixz="0" iyy="0.00549293" iyz="0" izz="0.00563333"/>
    </inertial>
  </link>
  <joint name="joint_4" type="prismatic">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.22 0 0" rpy="0 0 -0.25"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-0.1" upper="0.25" effort="500" velocity="0.5"/>
  </joint>
  <link name="link_4">
    <inertial>
      <origin xyz="0.005 0.01 0.075" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.00140588" ixy="-4.35096e-07" ixz="-2.36987e-05" iyy="0.00141017" iyz="0.000236197" izz="0.000287287"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link_4"/>
    <child link="tool"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="8.33333e-05" ixy="0" ixz="0" iyy="8.33333e-05" iyz="0" izz="8.33333e-05"/>
    </inertial>
  </link>
</robot>
