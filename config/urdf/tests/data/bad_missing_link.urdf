<?xml version="1.0"?>
<!-- Bad input: joint "foot_joint" names a child link, "ghost_link", that is not defined.
     Otherwise valid. -->
<robot name="bad_missing_link">
  <link name="base_link">
    <inertial>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="thigh">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="hip" type="revolute">
    <origin xyz="0 0.1 -0.05" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="5"/>
  </joint>
  <!-- The error: there is no <link name="ghost_link">. -->
  <joint name="foot_joint" type="fixed">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="thigh"/>
    <child link="ghost_link"/>
  </joint>
</robot>
