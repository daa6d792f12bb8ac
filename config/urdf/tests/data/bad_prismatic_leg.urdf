<?xml version="1.0"?>
<!-- Bad input for the importer (valid URDF): a two-legged robot whose leg "left" has a
     prismatic joint, left_slide, between base_link and left_foot; legs may only have revolute
     (or continuous) joints. Leg "right" is a correct hip-knee-foot chain. -->
<robot name="bad_prismatic_leg">
  <link name="base_link">
    <inertial>
      <mass value="3.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>

  <!-- left: hip (revolute), then the prismatic slide, then the foot -->
  <joint name="left_hip" type="revolute">
    <origin xyz="0 0.1 -0.05" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="left_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="5"/>
  </joint>
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <!-- The error: a prismatic joint in the leg. -->
  <joint name="left_slide" type="prismatic">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="left_thigh"/>
    <child link="left_shin"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.05" effort="100" velocity="0.5"/>
  </joint>
  <link name="left_shin">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="left_foot_joint" type="fixed">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="left_shin"/>
    <child link="left_foot"/>
  </joint>
  <link name="left_foot">
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>

  <!-- right: hip and knee (revolute), then the foot -->
  <joint name="right_hip" type="revolute">
    <origin xyz="0 -0.1 -0.05" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="right_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="5"/>
  </joint>
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="right_knee" type="revolute">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="right_thigh"/>
    <child link="right_shin"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.5" effort="20" velocity="5"/>
  </joint>
  <link name="right_shin">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="right_foot_joint" type="fixed">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="right_shin"/>
    <child link="right_foot"/>
  </joint>
  <link name="right_foot">
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
</robot>
