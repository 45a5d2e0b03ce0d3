<?xml version="1.0"?>
<robot name="mini">
  <link name="base">
    <inertial><origin xyz="0 0 0"/><mass value="10"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="thigh">
    <inertial><origin xyz="0 0 -0.1"/><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="wheel">
    <inertial><origin xyz="0 0 0"/><mass value="1"/><inertia ixx="0.003" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.003"/></inertial>
  </link>
  <joint name="hip" type="revolute">
    <parent link="base"/><child link="thigh"/>
    <origin xyz="5000 0.1 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="10"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="thigh"/><child link="wheel"/>
    <origin xyz="0 0 -0.3"/><axis xyz="0 1 0"/>
    <limit effort="20" velocity="30"/>
  </joint>
</robot>
