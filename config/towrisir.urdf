<?xml version="1.0"?>
<!-- TowrISIR: a HyQ2Max-like hydraulic quadruped trunk with a wheel at the end of each leg and a
     6-joint arm (Belhadj et al.). Every number and its source: docs/robot-model.md.
     The order in which the joints are declared is the joint order of wbcd (velocity order):
     legs LF RF LH RH by HAA HFE KFE, wheels LF RF LH RH, arm 1..6. Units: m, kg, kg m^2, rad,
     rad/s, N m. Frames: x forward, y left, z up; every leg and arm link frame is its joint frame. -->
<robot name="towrisir">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="40"/>
      <inertia ixx="0.54" ixy="0" ixz="0" iyy="2.24133" iyz="0" izz="2.56533"/>
    </inertial>
    <collision>
      <geometry><box size="0.8 0.36 0.18"/></geometry>
    </collision>
  </link>
  <link name="lf_hip">
    <inertial>
      <origin xyz="0 0.04 0" rpy="0 0 0"/>
      <mass value="2.8"/>
      <inertia ixx="0.00466667" ixy="0" ixz="0" iyy="0.00466667" iyz="0" izz="0.00466667"/>
    </inertial>
  </link>
  <link name="lf_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="3.6"/>
      <inertia ixx="0.03996" ixy="0" ixz="0" iyy="0.03996" iyz="0" izz="0.00216"/>
    </inertial>
  </link>
  <link name="lf_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.02938" ixy="0" ixz="0" iyy="0.02938" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="rf_hip">
    <inertial>
      <origin xyz="0 -0.04 0" rpy="0 0 0"/>
      <mass value="2.8"/>
      <inertia ixx="0.00466667" ixy="0" ixz="0" iyy="0.00466667" iyz="0" izz="0.00466667"/>
    </inertial>
  </link>
  <link name="rf_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="3.6"/>
      <inertia ixx="0.03996" ixy="0" ixz="0" iyy="0.03996" iyz="0" izz="0.00216"/>
    </inertial>
  </link>
  <link name="rf_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.02938" ixy="0" ixz="0" iyy="0.02938" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="lh_hip">
    <inertial>
      <origin xyz="0 0.04 0" rpy="0 0 0"/>
      <mass value="2.8"/>
      <inertia ixx="0.00466667" ixy="0" ixz="0" iyy="0.00466667" iyz="0" izz="0.00466667"/>
    </inertial>
  </link>
  <link name="lh_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="3.6"/>
      <inertia ixx="0.03996" ixy="0" ixz="0" iyy="0.03996" iyz="0" izz="0.00216"/>
    </inertial>
  </link>
  <link name="lh_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.02938" ixy="0" ixz="0" iyy="0.02938" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="rh_hip">
    <inertial>
      <origin xyz="0 -0.04 0" rpy="0 0 0"/>
      <mass value="2.8"/>
      <inertia ixx="0.00466667" ixy="0" ixz="0" iyy="0.00466667" iyz="0" izz="0.00466667"/>
    </inertial>
  </link>
  <link name="rh_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="3.6"/>
      <inertia ixx="0.03996" ixy="0" ixz="0" iyy="0.03996" iyz="0" izz="0.00216"/>
    </inertial>
  </link>
  <link name="rh_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.02938" ixy="0" ixz="0" iyy="0.02938" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="lf_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00541667" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.00541667"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.1" length="0.05"/></geometry>
    </collision>
  </link>
  <link name="rf_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00541667" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.00541667"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.1" length="0.05"/></geometry>
    </collision>
  </link>
  <link name="lh_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00541667" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.00541667"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.1" length="0.05"/></geometry>
    </collision>
  </link>
  <link name="rh_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00541667" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.00541667"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.1" length="0.05"/></geometry>
    </collision>
  </link>
  <link name="arm_link_1">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.00233333" ixy="0" ixz="0" iyy="0.00233333" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <link name="arm_link_2">
    <inertial>
      <origin xyz="0.175 0 0" rpy="0 0 0"/>
      <mass value="2.2"/>
      <inertia ixx="0.00176" ixy="0" ixz="0" iyy="0.0233383" iyz="0" izz="0.0233383"/>
    </inertial>
  </link>
  <link name="arm_link_3">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.00098" ixy="0" ixz="0" iyy="0.01249" iyz="0" izz="0.01249"/>
    </inertial>
  </link>
  <link name="arm_link_4">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00027" ixy="0" ixz="0" iyy="0.000315" iyz="0" izz="0.000315"/>
    </inertial>
  </link>
  <link name="arm_link_5">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.0002625" iyz="0" izz="0.0002625"/>
    </inertial>
  </link>
  <link name="arm_link_6">
    <inertial>
      <origin xyz="0.04 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000379167" iyz="0" izz="0.000379167"/>
    </inertial>
    <collision>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>
  <link name="arm_ee">
  </link>
  <joint name="lf_haa" type="revolute">
    <parent link="base"/>
    <child link="lf_hip"/>
    <origin xyz="0.37 0.17 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.75" upper="0.75" effort="160" velocity="10"/>
  </joint>
  <joint name="lf_hfe" type="revolute">
    <parent link="lf_hip"/>
    <child link="lf_upper_leg"/>
    <origin xyz="0 0.08 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="250" velocity="10"/>
  </joint>
  <joint name="lf_kfe" type="revolute">
    <parent link="lf_upper_leg"/>
    <child link="lf_lower_leg"/>
    <origin xyz="0 0 -0.36" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="0" effort="250" velocity="10"/>
  </joint>
  <joint name="rf_haa" type="revolute">
    <parent link="base"/>
    <child link="rf_hip"/>
    <origin xyz="0.37 -0.17 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.75" upper="0.75" effort="160" velocity="10"/>
  </joint>
  <joint name="rf_hfe" type="revolute">
    <parent link="rf_hip"/>
    <child link="rf_upper_leg"/>
    <origin xyz="0 -0.08 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="250" velocity="10"/>
  </joint>
  <joint name="rf_kfe" type="revolute">
    <parent link="rf_upper_leg"/>
    <child link="rf_lower_leg"/>
    <origin xyz="0 0 -0.36" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="0" effort="250" velocity="10"/>
  </joint>
  <joint name="lh_haa" type="revolute">
    <parent link="base"/>
    <child link="lh_hip"/>
    <origin xyz="-0.37 0.17 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.75" upper="0.75" effort="160" velocity="10"/>
  </joint>
  <joint name="lh_hfe" type="revolute">
    <parent link="lh_hip"/>
    <child link="lh_upper_leg"/>
    <origin xyz="0 0.08 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="250" velocity="10"/>
  </joint>
  <joint name="lh_kfe" type="revolute">
    <parent link="lh_upper_leg"/>
    <child link="lh_lower_leg"/>
    <origin xyz="0 0 -0.36" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="0" effort="250" velocity="10"/>
  </joint>
  <joint name="rh_haa" type="revolute">
    <parent link="base"/>
    <child link="rh_hip"/>
    <origin xyz="-0.37 -0.17 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.75" upper="0.75" effort="160" velocity="10"/>
  </joint>
  <joint name="rh_hfe" type="revolute">
    <parent link="rh_hip"/>
    <child link="rh_upper_leg"/>
    <origin xyz="0 -0.08 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="250" velocity="10"/>
  </joint>
  <joint name="rh_kfe" type="revolute">
    <parent link="rh_upper_leg"/>
    <child link="rh_lower_leg"/>
    <origin xyz="0 0 -0.36" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="0" effort="250" velocity="10"/>
  </joint>
  <joint name="lf_wheel" type="continuous">
    <parent link="lf_lower_leg"/>
    <child link="lf_wheel"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="40" velocity="30"/>
  </joint>
  <joint name="rf_wheel" type="continuous">
    <parent link="rf_lower_leg"/>
    <child link="rf_wheel"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="40" velocity="30"/>
  </joint>
  <joint name="lh_wheel" type="continuous">
    <parent link="lh_lower_leg"/>
    <child link="lh_wheel"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="40" velocity="30"/>
  </joint>
  <joint name="rh_wheel" type="continuous">
    <parent link="rh_lower_leg"/>
    <child link="rh_wheel"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="40" velocity="30"/>
  </joint>
  <joint name="arm_1" type="revolute">
    <parent link="base"/>
    <child link="arm_link_1"/>
    <origin xyz="0.25 0 0.09" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="60" velocity="3"/>
  </joint>
  <joint name="arm_2" type="revolute">
    <parent link="arm_link_1"/>
    <child link="arm_link_2"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="60" velocity="3"/>
  </joint>
  <joint name="arm_3" type="revolute">
    <parent link="arm_link_2"/>
    <child link="arm_link_3"/>
    <origin xyz="0.35 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="40" velocity="3"/>
  </joint>
  <joint name="arm_4" type="revolute">
    <parent link="arm_link_3"/>
    <child link="arm_link_4"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.1" upper="3.1" effort="12" velocity="5"/>
  </joint>
  <joint name="arm_5" type="revolute">
    <parent link="arm_link_4"/>
    <child link="arm_link_5"/>
    <origin xyz="0.06 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="12" velocity="5"/>
  </joint>
  <joint name="arm_6" type="revolute">
    <parent link="arm_link_5"/>
    <child link="arm_link_6"/>
    <origin xyz="0.06 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.1" upper="3.1" effort="6" velocity="5"/>
  </joint>
  <joint name="arm_ee_fixed" type="fixed">
    <parent link="arm_link_6"/>
    <child link="arm_ee"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
  </joint>
</robot>
