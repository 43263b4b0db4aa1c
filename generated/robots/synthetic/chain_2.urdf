<?xml version="1.0"?>
<!-- Synthetic 2-joint revolute chain: the first 2 joints of the 7-joint master arm, with a fixed tool. Written by make_chains.py (deterministic); do not edit. -->
<robot name="chain_2">
  <link name="base_link"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="100" velocity="2"/>
  </joint>
  <link name="link_1">
    <inertial>
      <origin xyz="0 -0.02 0.15" rpy="0 0 0.3"/>
      <mass value="3.5"/>
      <inertia ixx="0.0285087" ixy="0" ixz="0" iyy="0.0297792" iyz="0" izz="0.00578783"/>
    </inertial>
  </link>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0.05 0.15" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4" upper="2.4" effort="100" velocity="2"/>
  </joint>
  <link name="link_2">
    <inertial>
      <origin xyz="0.165 0 0.015" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.0041" ixy="0" ixz="0" iyy="0.0288605" iyz="-0.000175238" izz="0.0296895"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link_2"/>
    <child link="tool"/>
    <origin xyz="0.33 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="8.33333e-05" ixy="0" ixz="0" iyy="8.33333e-05" iyz="0" izz="8.33333e-05"/>
    </inertial>
  </link>
</robot>
