<?xml version="1.0"?>
<!-- Synthetic 24-joint revolute chain: the 7-joint master arm and its joints 2-7 repeated, smaller and lighter, with a fixed tool. Written by make_chains.py (deterministic); do not edit. -->
<robot name="chain_24">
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
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.33 0 0" rpy="1.5707963267948966 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="100" velocity="2"/>
  </joint>
  <link name="link_3">
    <inertial>
      <origin xyz="0.01 0 0.14" rpy="0 0.25 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.0181099" ixy="0" ixz="0" iyy="0.0187417" iyz="0" izz="0.0028782"/>
    </inertial>
  </link>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.28" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.6" upper="2.6" effort="100" velocity="2"/>
  </joint>
  <link name="link_4">
    <inertial>
      <origin xyz="-0.012 0.125 0" rpy="0 0 0"/>
      <mass value="2.2"/>
      <inertia ixx="0.011" ixy="-0.00331289" ixz="0" iyy="0.00313357" iyz="0" izz="0.0126317"/>
    </inertial>
  </link>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 -0.25 0.03" rpy="0.2 -0.1 0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <link name="link_5">
    <inertial>
      <origin xyz="0 0.01 0.1" rpy="0.15 -0.1 0.2"/>
      <mass value="1.6"/>
      <inertia ixx="0.00575147" ixy="0" ixz="0" iyy="0.00598667" iyz="0" izz="0.00107147"/>
    </inertial>
  </link>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.05 0 0.2" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-2.8" upper="2.8" effort="100" velocity="2"/>
  </joint>
  <link name="link_6">
    <inertial>
      <origin xyz="0.07 0.008 -0.005" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.000833035" ixy="-0.000573885" ixz="0" iyy="0.00194777" iyz="0" izz="0.00232"/>
    </inertial>
  </link>
  <joint name="joint_7" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="0.14 0 0" rpy="0.1 0.2 -0.3"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <link name="link_7">
    <inertial>
      <origin xyz="0.05 0 0.006" rpy="0.3 0.1 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.0003936" ixy="0" ixz="0" iyy="0.000820267" iyz="0" izz="0.000906667"/>
    </inertial>
  </link>
  <joint name="joint_8" type="revolute">
    <parent link="link_7"/>
    <child link="link_8"/>
    <origin xyz="0 0.04 0.12" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4" upper="2.4" effort="100" velocity="2"/>
  </joint>
  <link name="link_8">
    <inertial>
      <origin xyz="0.132 0 0.012" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.0015744" ixy="0" ixz="0" iyy="0.0110824" iyz="-6.72915e-05" izz="0.0114008"/>
    </inertial>
  </link>
  <joint name="joint_9" type="revolute">
    <parent link="link_8"/>
    <child link="link_9"/>
    <origin xyz="0.264 0 0" rpy="1.5707963267948966 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="100" velocity="2"/>
  </joint>
  <link name="link_9">
    <inertial>
      <origin xyz="0.008 0 0.112" rpy="0 0.25 0"/>
      <mass value="1.56"/>
      <inertia ixx="0.00695419" ixy="0" ixz="0" iyy="0.0071968" iyz="0" izz="0.00110523"/>
    </inertial>
  </link>
  <joint name="joint_10" type="revolute">
    <parent link="link_9"/>
    <child link="link_10"/>
    <origin xyz="0 0 0.224" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.6" upper="2.6" effort="100" velocity="2"/>
  </joint>
  <link name="link_10">
    <inertial>
      <origin xyz="-0.0096 0.1 0" rpy="0 0 0"/>
      <mass value="1.32"/>
      <inertia ixx="0.00422399" ixy="-0.00127215" ixz="0" iyy="0.00120329" iyz="0" izz="0.00485056"/>
    </inertial>
  </link>
  <joint name="joint_11" type="revolute">
    <parent link="link_10"/>
    <child link="link_11"/>
    <origin xyz="0 -0.2 0.024" rpy="0.2 -0.1 0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <link name="link_11">
    <inertial>
      <origin xyz="0 0.008 0.08" rpy="0.15 -0.1 0.2"/>
      <mass value="0.96"/>
      <inertia ixx="0.00220856" ixy="0" ixz="0" iyy="0.00229888" iyz="0" izz="0.000411443"/>
    </inertial>
  </link>
  <joint name="joint_12" type="revolute">
    <parent link="link_11"/>
    <child link="link_12"/>
    <origin xyz="0.04 0 0.16" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-2.8" upper="2.8" effort="100" velocity="2"/>
  </joint>
  <link name="link_12">
    <inertial>
      <origin xyz="0.056 0.0064 -0.004" rpy="0 0 0"/>
      <mass value="0.72"/>
      <inertia ixx="0.000319885" ixy="-0.000220372" ixz="0" iyy="0.000747942" iyz="0" izz="0.00089088"/>
    </inertial>
  </link>
  <joint name="joint_13" type="revolute">
    <parent link="link_12"/>
    <child link="link_13"/>
    <origin xyz="0.112 0 0" rpy="0.1 0.2 -0.3"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <link name="link_13">
    <inertial>
      <origin xyz="0.04 0 0.0048" rpy="0.3 0.1 0"/>
      <mass value="0.48"/>
      <inertia ixx="0.000151142" ixy="0" ixz="0" iyy="0.000314982" iyz="0" izz="0.00034816"/>
    </inertial>
  </link>
  <joint name="joint_14" type="revolute">
    <parent link="link_13"/>
    <child link="link_14"/>
    <origin xyz="0 0.032 0.096" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4" upper="2.4" effort="100" velocity="2"/>
  </joint>
  <link name="link_14">
    <inertial>
      <origin xyz="0.1056 0 0.0096" rpy="0 0 0"/>
      <mass value="1.08"/>
      <inertia ixx="0.00060457" ixy="0" ixz="0" iyy="0.00425566" iyz="-2.58399e-05" izz="0.00437789"/>
    </inertial>
  </link>
  <joint name="joint_15" type="revolute">
    <parent link="link_14"/>
    <child link="link_15"/>
    <origin xyz="0.2112 0 0" rpy="1.5707963267948966 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="100" velocity="2"/>
  </joint>
  <link name="link_15">
    <inertial>
      <origin xyz="0.0064 0 0.0896" rpy="0 0.25 0"/>
      <mass value="0.936"/>
      <inertia ixx="0.00267041" ixy="0" ixz="0" iyy="0.00276357" iyz="0" izz="0.000424408"/>
    </inertial>
  </link>
  <joint name="joint_16" type="revolute">
    <parent link="link_15"/>
    <child link="link_16"/>
    <origin xyz="0 0 0.1792" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.6" upper="2.6" effort="100" velocity="2"/>
  </joint>
  <link name="link_16">
    <inertial>
      <origin xyz="-0.00768 0.08 0" rpy="0 0 0"/>
      <mass value="0.792"/>
      <inertia ixx="0.00162201" ixy="-0.000488505" ixz="0" iyy="0.000462063" iyz="0" izz="0.00186262"/>
    </inertial>
  </link>
  <joint name="joint_17" type="revolute">
    <parent link="link_16"/>
    <child link="link_17"/>
    <origin xyz="0 -0.16 0.0192" rpy="0.2 -0.1 0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <link name="link_17">
    <inertial>
      <origin xyz="0 0.0064 0.064" rpy="0.15 -0.1 0.2"/>
      <mass value="0.576"/>
      <inertia ixx="0.000848088" ixy="0" ixz="0" iyy="0.00088277" iyz="0" izz="0.000157994"/>
    </inertial>
  </link>
  <joint name="joint_18" type="revolute">
    <parent link="link_17"/>
    <child link="link_18"/>
    <origin xyz="0.032 0 0.128" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-2.8" upper="2.8" effort="100" velocity="2"/>
  </joint>
  <link name="link_18">
    <inertial>
      <origin xyz="0.0448 0.00512 -0.0032" rpy="0 0 0"/>
      <mass value="0.432"/>
      <inertia ixx="0.000122836" ixy="-8.46228e-05" ixz="0" iyy="0.00028721" iyz="0" izz="0.000342098"/>
    </inertial>
  </link>
  <joint name="joint_19" type="revolute">
    <parent link="link_18"/>
    <child link="link_19"/>
    <origin xyz="0.0896 0 0" rpy="0.1 0.2 -0.3"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <link name="link_19">
    <inertial>
      <origin xyz="0.032 0 0.00384" rpy="0.3 0.1 0"/>
      <mass value="0.288"/>
      <inertia ixx="5.80387e-05" ixy="0" ixz="0" iyy="0.000120953" iyz="0" izz="0.000133693"/>
    </inertial>
  </link>
  <joint name="joint_20" type="revolute">
    <parent link="link_19"/>
    <child link="link_20"/>
    <origin xyz="0 0.0256 0.0768" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4" upper="2.4" effort="100" velocity="2"/>
  </joint>
  <link name="link_20">
    <inertial>
      <origin xyz="0.08448 0 0.00768" rpy="0 0 0"/>
      <mass value="0.648"/>
      <inertia ixx="0.000232155" ixy="0" ixz="0" iyy="0.00163417" iyz="-9.92253e-06" izz="0.00168111"/>
    </inertial>
  </link>
  <joint name="joint_21" type="revolute">
    <parent link="link_20"/>
    <child link="link_21"/>
    <origin xyz="0.16896 0 0" rpy="1.5707963267948966 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="100" velocity="2"/>
  </joint>
  <link name="link_21">
    <inertial>
      <origin xyz="0.00512 0 0.07168" rpy="0 0.25 0"/>
      <mass value="0.5616"/>
      <inertia ixx="0.00102544" ixy="0" ixz="0" iyy="0.00106121" iyz="0" izz="0.000162973"/>
    </inertial>
  </link>
  <joint name="joint_22" type="revolute">
    <parent link="link_21"/>
    <child link="link_22"/>
    <origin xyz="0 0 0.14336" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.6" upper="2.6" effort="100" velocity="2"/>
  </joint>
  <link name="link_22">
    <inertial>
      <origin xyz="-0.006144 0.064 0" rpy="0 0 0"/>
      <mass value="0.4752"/>
      <inertia ixx="0.000622852" ixy="-0.000187586" ixz="0" iyy="0.000177432" iyz="0" izz="0.000715244"/>
    </inertial>
  </link>
  <joint name="joint_23" type="revolute">
    <parent link="link_22"/>
    <child link="link_23"/>
    <origin xyz="0 -0.128 0.01536" rpy="0.2 -0.1 0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <link name="link_23">
    <inertial>
      <origin xyz="0 0.00512 0.0512" rpy="0.15 -0.1 0.2"/>
      <mass value="0.3456"/>
      <inertia ixx="0.000325666" ixy="0" ixz="0" iyy="0.000338984" iyz="0" izz="6.06698e-05"/>
    </inertial>
  </link>
  <joint name="joint_24" type="revolute">
    <parent link="link_23"/>
    <child link="link_24"/>
    <origin xyz="0.0256 0 0.1024" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-2.8" upper="2.8" effort="100" velocity="2"/>
  </joint>
  <link name="link_24">
    <inertial>
      <origin xyz="0.03584 0.004096 -0.00256" rpy="0 0 0"/>
      <mass value="0.2592"/>
      <inertia ixx="4.7169e-05" ixy="-3.24951e-05" ixz="0" iyy="0.000110289" iyz="0" izz="0.000131366"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link_24"/>
    <child link="tool"/>
    <origin xyz="0.07168 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="8.33333e-05" ixy="0" ixz="0" iyy="8.33333e-05" iyz="0" izz="8.33333e-05"/>
    </inertial>
  </link>
</robot>
