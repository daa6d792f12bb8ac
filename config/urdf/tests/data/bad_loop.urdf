<?xml version="1.0"?>
<!-- Bad input: a kinematic loop. Link "shin" is the child of two joints (knee from thigh, and
     brace straight from base_link), so the links do not form a tree. Otherwise valid. -->
<robot name="bad_loop">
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
  <link name="shin">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <link name="foot"/>
  <joint name="hip" type="revolute">
    <origin xyz="0 0.1 -0.05" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="5"/>
  </joint>
  <joint name="knee" type="revolute">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="thigh"/>
    <child link="shin"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.5" effort="20" velocity="5"/>
  </joint>
  <!-- The error: a second parent for shin. -->
  <joint name="brace" type="fixed">
    <origin xyz="0 0.1 -0.25" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="shin"/>
  </joint>
  <joint name="foot_joint" type="fixed">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="shin"/>
    <child link="foot"/>
  </joint>
</robot>
