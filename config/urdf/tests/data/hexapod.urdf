<?xml version="1.0"?>
<!-- An invented six-legged walker (our own design, not a real robot), plain URDF: a test
     fixture for the URDF importer, cross-checked against KDL (kdl_parser).
     Body 0.30 x 0.20 x 0.08 m, 4 kg. Six legs l1 l2 l3 (left, front to back) and r1 r2 r3
     (right), ~0.25 m long: a fixed <leg>_mount_joint to <leg>_mount (yawed +-30, +-90, +-150 deg;
     l3's also rolled 3 deg), then revolute <leg>_coxa (axis z), <leg>_femur (y), <leg>_tibia (y)
     and a fixed <leg>_foot_joint to <leg>_foot (collision sphere, r = 0.012 m).
     Cases for an importer: l1 and r2 have a fixed <leg>_knee_sensor link between femur and tibia
     (l1's with an inertial, r2's without); l2's femur axis is 0 0.6 0.8 and r2's coxa axis
     0.28 0 0.96 (oblique, unit length); r3's tibia is continuous; the IMU (imu_link) sits behind
     two fixed joints with rotated frames, via imu_mount. Lengths in m, angles in rad. -->
<robot name="legato_hexapod">

  <link name="base_link">
    <inertial>
      <origin xyz="0.005 0 0.01" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.015467" ixy="0" ixz="0" iyy="0.032133" iyz="0" izz="0.043333"/>
    </inertial>
    <visual>
      <geometry><box size="0.3 0.2 0.08"/></geometry>
    </visual>
    <collision>
      <geometry><box size="0.3 0.2 0.08"/></geometry>
    </collision>
  </link>

  <!-- IMU: base_link -> imu_mount (a bracket, yawed 45 deg and tilted) -> imu_link (the chip,
       mounted upside down and turned by -90 deg). -->
  <joint name="imu_mount_joint" type="fixed">
    <origin xyz="0.06 -0.02 0.045" rpy="0.06981317007977318 -0.03490658503988659 0.7853981633974483"/>
    <parent link="base_link"/>
    <child link="imu_mount"/>
  </joint>
  <link name="imu_mount"/>
  <joint name="imu_joint" type="fixed">
    <origin xyz="0.01 0.005 0.008" rpy="3.141592653589793 0 -1.5707963267948966"/>
    <parent link="imu_mount"/>
    <child link="imu_link"/>
  </joint>
  <link name="imu_link"/>

  <!-- ================= leg l1 (left front) ================= -->
  <joint name="l1_mount_joint" type="fixed">
    <origin xyz="0.15 0.1 0" rpy="0 0 0.5235987755982988"/>
    <parent link="base_link"/>
    <child link="l1_mount"/>
  </joint>
  <link name="l1_mount"/>
  <joint name="l1_coxa" type="revolute">
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <parent link="l1_mount"/>
    <child link="l1_coxa_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7854" upper="0.7854" effort="6.0" velocity="5.0"/>
  </joint>
  <link name="l1_coxa_link">
    <inertial>
      <origin xyz="0.022 0 0.003" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.0e-5" ixy="0" ixz="0" iyy="3.5e-5" iyz="0" izz="3.8e-5"/>
    </inertial>
  </link>
  <joint name="l1_femur" type="revolute">
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
    <parent link="l1_coxa_link"/>
    <child link="l1_femur_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="8.0" velocity="5.0"/>
  </joint>
  <link name="l1_femur_link">
    <inertial>
      <origin xyz="0.043 0.002 -0.004" rpy="0 0.10471975511965978 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.2e-5" ixy="1.0e-6" ixz="0" iyy="9.5e-5" iyz="0" izz="9.8e-5"/>
    </inertial>
  </link>
  <joint name="l1_knee_sensor_joint" type="fixed">
    <origin xyz="0.085 0 0" rpy="0 0.3490658503988659 0"/>
    <parent link="l1_femur_link"/>
    <child link="l1_knee_sensor"/>
  </joint>
  <link name="l1_knee_sensor">
    <inertial>
      <origin xyz="0.002 0 0.006" rpy="1.5707963267948966 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.0e-6" ixy="0" ixz="0" iyy="1.0e-6" iyz="0" izz="1.5e-6"/>
    </inertial>
  </link>
  <joint name="l1_tibia" type="revolute">
    <origin xyz="0.004 0 0" rpy="0 0.8726646259971648 0"/>
    <parent link="l1_knee_sensor"/>
    <child link="l1_tibia_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="1.0" effort="8.0" velocity="5.0"/>
  </joint>
  <link name="l1_tibia_link">
    <inertial>
      <origin xyz="0.058 0 0.001" rpy="0.20943951023931956 0 -0.05235987755982989"/>
      <mass value="0.1"/>
      <inertia ixx="6.0e-6" ixy="0" ixz="0" iyy="1.3e-4" iyz="0" izz="1.3e-4"/>
    </inertial>
  </link>
  <joint name="l1_foot_joint" type="fixed">
    <origin xyz="0.12 0 0" rpy="0 0 0"/>
    <parent link="l1_tibia_link"/>
    <child link="l1_foot"/>
  </joint>
  <link name="l1_foot">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>

  <!-- ================= leg l2 (left middle) ================= -->
  <joint name="l2_mount_joint" type="fixed">
    <origin xyz="0 0.1 0" rpy="0 0 1.5707963267948966"/>
    <parent link="base_link"/>
    <child link="l2_mount"/>
  </joint>
  <link name="l2_mount"/>
  <joint name="l2_coxa" type="revolute">
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <parent link="l2_mount"/>
    <child link="l2_coxa_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7854" upper="0.7854" effort="6.0" velocity="5.0"/>
  </joint>
  <link name="l2_coxa_link">
    <inertial>
      <origin xyz="0.022 0 0.003" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.0e-5" ixy="0" ixz="0" iyy="3.5e-5" iyz="0" izz="3.8e-5"/>
    </inertial>
  </link>
  <joint name="l2_femur" type="revolute">
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
    <parent link="l2_coxa_link"/>
    <child link="l2_femur_link"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-1.5708" upper="1.5708" effort="8.0" velocity="5.0"/>
  </joint>
  <link name="l2_femur_link">
    <inertial>
      <origin xyz="0.043 0.002 -0.004" rpy="0 0.10471975511965978 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.2e-5" ixy="1.0e-6" ixz="0" iyy="9.5e-5" iyz="0" izz="9.8e-5"/>
    </inertial>
  </link>
  <joint name="l2_tibia" type="revolute">
    <origin xyz="0.085 0 0" rpy="0 1.2217304763960306 0"/>
    <parent link="l2_femur_link"/>
    <child link="l2_tibia_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="1.0" effort="8.0" velocity="5.0"/>
  </joint>
  <link name="l2_tibia_link">
    <inertial>
      <origin xyz="0.058 0 0.001" rpy="0.20943951023931956 0 -0.05235987755982989"/>
      <mass value="0.1"/>
      <inertia ixx="6.0e-6" ixy="0" ixz="0" iyy="1.3e-4" iyz="0" izz="1.3e-4"/>
    </inertial>
  </link>
  <joint name="l2_foot_joint" type="fixed">
    <origin xyz="0.12 0 0" rpy="0 0 0"/>
    <parent link="l2_tibia_link"/>
    <child link="l2_foot"/>
  </joint>
  <link name="l2_foot">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>

  <!-- ================= leg l3 (left rear) ================= -->
  <joint name="l3_mount_joint" type="fixed">
    <origin xyz="-0.15 0.1 0" rpy="0.05235987755982989 0 2.6179938779914944"/>
    <parent link="base_link"/>
    <child link="l3_mount"/>
  </joint>
  <link name="l3_mount"/>
  <joint name="l3_coxa" type="revolute">
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <parent link="l3_mount"/>
    <child link="l3_coxa_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7854" upper="0.7854" effort="6.0" velocity="5.0"/>
  </joint>
  <link name="l3_coxa_link">
    <inertial>
      <origin xyz="0.022 0 0.003" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.0e-5" ixy="0" ixz="0" iyy="3.5e-5" iyz="0" izz="3.8e-5"/>
    </inertial>
  </link>
  <joint name="l3_femur" type="revolute">
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
    <parent link="l3_coxa_link"/>
    <child link="l3_femur_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="8.0" velocity="5.0"/>
  </joint>
  <link name="l3_femur_link">
    <inertial>
      <origin xyz="0.043 0.002 -0.004" rpy="0 0.10471975511965978 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.2e-5" ixy="1.0e-6" ixz="0" iyy="9.5e-5" iyz="0" izz="9.8e-5"/>
    </inertial>
  </link>
  <joint name="l3_tibia" type="revolute">
    <origin xyz="0.085 0 0" rpy="0 1.2217304763960306 0"/>
    <parent link="l3_femur_link"/>
    <child link="l3_tibia_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="1.0" effort="8.0" velocity="5.0"/>
  </joint>
  <link name="l3_tibia_link">
    <inertial>
      <origin xyz="0.058 0 0.001" rpy="0.20943951023931956 0 -0.05235987755982989"/>
      <mass value="0.1"/>
      <inertia ixx="6.0e-6" ixy="0" ixz="0" iyy="1.3e-4" iyz="0" izz="1.3e-4"/>
    </inertial>
  </link>
  <joint name="l3_foot_joint" type="fixed">
    <origin xyz="0.12 0 0" rpy="0 0 0"/>
    <parent link="l3_tibia_link"/>
    <child link="l3_foot"/>
  </joint>
  <link name="l3_foot">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>

  <!-- ================= leg r1 (right front) ================= -->
  <joint name="r1_mount_joint" type="fixed">
    <origin xyz="0.15 -0.1 0" rpy="0 0 -0.5235987755982988"/>
    <parent link="base_link"/>
    <child link="r1_mount"/>
  </joint>
  <link name="r1_mount"/>
  <joint name="r1_coxa" type="revolute">
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <parent link="r1_mount"/>
    <child link="r1_coxa_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7854" upper="0.7854" effort="6.0" velocity="5.0"/>
  </joint>
  <link name="r1_coxa_link">
    <inertial>
      <origin xyz="0.022 0 0.003" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.0e-5" ixy="0" ixz="0" iyy="3.5e-5" iyz="0" izz="3.8e-5"/>
    </inertial>
  </link>
  <joint name="r1_femur" type="revolute">
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
    <parent link="r1_coxa_link"/>
    <child link="r1_femur_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="8.0" velocity="5.0"/>
  </joint>
  <link name="r1_femur_link">
    <inertial>
      <origin xyz="0.043 0.002 -0.004" rpy="0 0.10471975511965978 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.2e-5" ixy="1.0e-6" ixz="0" iyy="9.5e-5" iyz="0" izz="9.8e-5"/>
    </inertial>
  </link>
  <joint name="r1_tibia" type="revolute">
    <origin xyz="0.085 0 0" rpy="0 1.2217304763960306 0"/>
    <parent link="r1_femur_link"/>
    <child link="r1_tibia_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="1.0" effort="8.0" velocity="5.0"/>
  </joint>
  <link name="r1_tibia_link">
    <inertial>
      <origin xyz="0.058 0 0.001" rpy="0.20943951023931956 0 -0.05235987755982989"/>
      <mass value="0.1"/>
      <inertia ixx="6.0e-6" ixy="0" ixz="0" iyy="1.3e-4" iyz="0" izz="1.3e-4"/>
    </inertial>
  </link>
  <joint name="r1_foot_joint" type="fixed">
    <origin xyz="0.12 0 0" rpy="0 0 0"/>
    <parent link="r1_tibia_link"/>
    <child link="r1_foot"/>
  </joint>
  <link name="r1_foot">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>

  <!-- ================= leg r2 (right middle) ================= -->
  <joint name="r2_mount_joint" type="fixed">
    <origin xyz="0 -0.1 0" rpy="0 0 -1.5707963267948966"/>
    <parent link="base_link"/>
    <child link="r2_mount"/>
  </joint>
  <link name="r2_mount"/>
  <joint name="r2_coxa" type="revolute">
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <parent link="r2_mount"/>
    <child link="r2_coxa_link"/>
    <axis xyz="0.28 0 0.96"/>
    <limit lower="-0.7854" upper="0.7854" effort="6.0" velocity="5.0"/>
  </joint>
  <link name="r2_coxa_link">
    <inertial>
      <origin xyz="0.022 0 0.003" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.0e-5" ixy="0" ixz="0" iyy="3.5e-5" iyz="0" izz="3.8e-5"/>
    </inertial>
  </link>
  <joint name="r2_femur" type="revolute">
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
    <parent link="r2_coxa_link"/>
    <child link="r2_femur_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="8.0" velocity="5.0"/>
  </joint>
  <link name="r2_femur_link">
    <inertial>
      <origin xyz="0.043 0.002 -0.004" rpy="0 0.10471975511965978 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.2e-5" ixy="1.0e-6" ixz="0" iyy="9.5e-5" iyz="0" izz="9.8e-5"/>
    </inertial>
  </link>
  <joint name="r2_knee_sensor_joint" type="fixed">
    <origin xyz="0.085 0 0" rpy="0 0.3490658503988659 0"/>
    <parent link="r2_femur_link"/>
    <child link="r2_knee_sensor"/>
  </joint>
  <link name="r2_knee_sensor"/>
  <joint name="r2_tibia" type="revolute">
    <origin xyz="0.004 0 0" rpy="0 0.8726646259971648 0"/>
    <parent link="r2_knee_sensor"/>
    <child link="r2_tibia_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="1.0" effort="8.0" velocity="5.0"/>
  </joint>
  <link name="r2_tibia_link">
    <inertial>
      <origin xyz="0.058 0 0.001" rpy="0.20943951023931956 0 -0.05235987755982989"/>
      <mass value="0.1"/>
      <inertia ixx="6.0e-6" ixy="0" ixz="0" iyy="1.3e-4" iyz="0" izz="1.3e-4"/>
    </inertial>
  </link>
  <joint name="r2_foot_joint" type="fixed">
    <origin xyz="0.12 0 0" rpy="0 0 0"/>
    <parent link="r2_tibia_link"/>
    <child link="r2_foot"/>
  </joint>
  <link name="r2_foot">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>

  <!-- ================= leg r3 (right rear) ================= -->
  <joint name="r3_mount_joint" type="fixed">
    <origin xyz="-0.15 -0.1 0" rpy="0 0 -2.6179938779914944"/>
    <parent link="base_link"/>
    <child link="r3_mount"/>
  </joint>
  <link name="r3_mount"/>
  <joint name="r3_coxa" type="revolute">
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <parent link="r3_mount"/>
    <child link="r3_coxa_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7854" upper="0.7854" effort="6.0" velocity="5.0"/>
  </joint>
  <link name="r3_coxa_link">
    <inertial>
      <origin xyz="0.022 0 0.003" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.0e-5" ixy="0" ixz="0" iyy="3.5e-5" iyz="0" izz="3.8e-5"/>
    </inertial>
  </link>
  <joint name="r3_femur" type="revolute">
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
    <parent link="r3_coxa_link"/>
    <child link="r3_femur_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="8.0" velocity="5.0"/>
  </joint>
  <link name="r3_femur_link">
    <inertial>
      <origin xyz="0.043 0.002 -0.004" rpy="0 0.10471975511965978 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.2e-5" ixy="1.0e-6" ixz="0" iyy="9.5e-5" iyz="0" izz="9.8e-5"/>
    </inertial>
  </link>
  <joint name="r3_tibia" type="continuous">
    <origin xyz="0.085 0 0" rpy="0 1.2217304763960306 0"/>
    <parent link="r3_femur_link"/>
    <child link="r3_tibia_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="8.0" velocity="5.0"/>
  </joint>
  <link name="r3_tibia_link">
    <inertial>
      <origin xyz="0.058 0 0.001" rpy="0.20943951023931956 0 -0.05235987755982989"/>
      <mass value="0.1"/>
      <inertia ixx="6.0e-6" ixy="0" ixz="0" iyy="1.3e-4" iyz="0" izz="1.3e-4"/>
    </inertial>
  </link>
  <joint name="r3_foot_joint" type="fixed">
    <origin xyz="0.12 0 0" rpy="0 0 0"/>
    <parent link="r3_tibia_link"/>
    <child link="r3_foot"/>
  </joint>
  <link name="r3_foot">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>

</robot>
