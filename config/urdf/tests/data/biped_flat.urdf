<?xml version="1.0"?>
<!-- A small biped with flat feet (our own design, valid URDF): a test fixture for the URDF
     importer. Base link pelvis (with an inertial), an IMU link fixed to the pelvis, and two legs
     l and r of 6 revolute joints each: <side>_hip_yaw (z), <side>_hip_roll (x), <side>_hip_pitch
     (y), <side>_knee (y), <side>_ankle_pitch (y), <side>_ankle_roll (x). A fixed
     <side>_sole_joint attaches <side>_sole 0.04 m below the ankle; its collision box
     (0.2 x 0.1 x 0.01 m) is offset 0.005 m up so that the sole frame is at the box's bottom face.
     Thigh and shin 0.3 m; hips 0.16 m apart. Lengths in m, angles in rad, masses in kg. -->
<robot name="legato_biped_flat">

  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.035"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.15 0.25 0.1"/></geometry>
    </collision>
  </link>

  <joint name="imu_joint" type="fixed">
    <origin xyz="0.02 0 0.06" rpy="0 0 1.5707963267948966"/>
    <parent link="pelvis"/>
    <child link="imu_link"/>
  </joint>
  <link name="imu_link"/>

  <!-- ================= leg l (left) ================= -->
  <joint name="l_hip_yaw" type="revolute">
    <origin xyz="0 0.08 -0.06" rpy="0 0 0"/>
    <parent link="pelvis"/>
    <child link="l_hip_yaw_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="60" velocity="8"/>
  </joint>
  <link name="l_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="l_hip_roll" type="revolute">
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <parent link="l_hip_yaw_link"/>
    <child link="l_hip_roll_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="60" velocity="8"/>
  </joint>
  <link name="l_hip_roll_link">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0007" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <joint name="l_hip_pitch" type="revolute">
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <parent link="l_hip_roll_link"/>
    <child link="l_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="1.0" effort="60" velocity="8"/>
  </joint>
  <link name="l_thigh">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.0015"/>
    </inertial>
  </link>
  <joint name="l_knee" type="revolute">
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <parent link="l_thigh"/>
    <child link="l_shin"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.4" effort="60" velocity="8"/>
  </joint>
  <link name="l_shin">
    <inertial>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="l_ankle_pitch" type="revolute">
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <parent link="l_shin"/>
    <child link="l_ankle_pitch_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="0.8" effort="60" velocity="8"/>
  </joint>
  <link name="l_ankle_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="l_ankle_roll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="l_ankle_pitch_link"/>
    <child link="l_ankle_roll_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="60" velocity="8"/>
  </joint>
  <link name="l_ankle_roll_link">
    <inertial>
      <origin xyz="0.02 0 -0.02" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0013"/>
    </inertial>
  </link>
  <joint name="l_sole_joint" type="fixed">
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <parent link="l_ankle_roll_link"/>
    <child link="l_sole"/>
  </joint>
  <link name="l_sole">
    <collision>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <geometry><box size="0.2 0.1 0.01"/></geometry>
    </collision>
  </link>

  <!-- ================= leg r (right) ================= -->
  <joint name="r_hip_yaw" type="revolute">
    <origin xyz="0 -0.08 -0.06" rpy="0 0 0"/>
    <parent link="pelvis"/>
    <child link="r_hip_yaw_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="60" velocity="8"/>
  </joint>
  <link name="r_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="r_hip_roll" type="revolute">
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <parent link="r_hip_yaw_link"/>
    <child link="r_hip_roll_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="60" velocity="8"/>
  </joint>
  <link name="r_hip_roll_link">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0007" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <joint name="r_hip_pitch" type="revolute">
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <parent link="r_hip_roll_link"/>
    <child link="r_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="1.0" effort="60" velocity="8"/>
  </joint>
  <link name="r_thigh">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.0015"/>
    </inertial>
  </link>
  <joint name="r_knee" type="revolute">
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <parent link="r_thigh"/>
    <child link="r_shin"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.4" effort="60" velocity="8"/>
  </joint>
  <link name="r_shin">
    <inertial>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="r_ankle_pitch" type="revolute">
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <parent link="r_shin"/>
    <child link="r_ankle_pitch_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="0.8" effort="60" velocity="8"/>
  </joint>
  <link name="r_ankle_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="r_ankle_roll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="r_ankle_pitch_link"/>
    <child link="r_ankle_roll_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="60" velocity="8"/>
  </joint>
  <link name="r_ankle_roll_link">
    <inertial>
      <origin xyz="0.02 0 -0.02" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0013"/>
    </inertial>
  </link>
  <joint name="r_sole_joint" type="fixed">
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <parent link="r_ankle_roll_link"/>
    <child link="r_sole"/>
  </joint>
  <link name="r_sole">
    <collision>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <geometry><box size="0.2 0.1 0.01"/></geometry>
    </collision>
  </link>

</robot>
