# iCub (iCubGenova04), IIT's humanoid: the robot of the real walking log in
# ../shared/data/icub_walking (docs/offline.md works through it). Check it with
# `legato-config-check config/examples/icub.yaml`.
#
# The robot: section is iCubGenova04.urdf (the model the log was recorded with) folded into
# legato's chains: the base is root_link (x backward, y right, z up); each leg's revolute joints
# from the hip to the ankle, with the fixed joints between them (the force/torque sensor frames)
# folded into the next joint's origin; the foot is the sole frame's origin (l_sole, r_sole), as a
# point (radius 0); the IMU is root_link_imu_frame. Link masses are left out: contact comes from
# the feet's force/torque sensors here, not from joint torques, so the legs' own weight is not
# needed.
robot:
  name: icub_genova04
  total_mass: 33.077            # kg, the sum of the URDF's link masses
  imu: {xyz: [0.085155, -0.011, -0.112309], rpy_deg: [-120.0000062, 0, -90]}   # root_link_imu_frame
  # The legs: the twelve leg joints of the log, in the URDF's own names.
  legs:
    - name: left
      joints:
        - name: l_hip_pitch
          origin: {xyz: [0.0064515, -0.026, -0.119913], rpy_deg: [0, 0, 180]}
          axis: [0, -1, 0]
        - name: l_hip_roll
          origin: {xyz: [0, 0.0441, 0], rpy_deg: [0, 0, 0]}
          axis: [1, 0, 0]
        - name: l_hip_yaw
          origin: {xyz: [-0.0008575, 0, -0.0887], rpy_deg: [0, 0, 0]}
          axis: [0, 0, 1]
        - name: l_knee
          origin: {xyz: [0, 0, -0.145825], rpy_deg: [0, 0, 0]}
          axis: [0, -1, 0]
        - name: l_ankle_pitch
          origin: {xyz: [0, 0, -0.2005], rpy_deg: [0, 0, 0]}
          axis: [0, 1, 0]
        - name: l_ankle_roll
          origin: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}
          axis: [1, 0, 0]
      foot: {xyz: [0, 0, -0.0645], radius: 0.0}   # the sole frame's origin
    - name: right
      joints:
        - name: r_hip_pitch
          origin: {xyz: [0.0064515, 0.026, -0.119913], rpy_deg: [0, 0, 180]}
          axis: [0, -1, 0]
        - name: r_hip_roll
          origin: {xyz: [0, -0.0441, 0], rpy_deg: [0, 0, 0]}
          axis: [-1, 0, 0]
        - name: r_hip_yaw
          origin: {xyz: [-0.0008575, 0, -0.0887], rpy_deg: [0, 0, 0]}
          axis: [0, 0, -1]
        - name: r_knee
          origin: {xyz: [0, 0, -0.145825], rpy_deg: [0, 0, 0]}
          axis: [0, -1, 0]
        - name: r_ankle_pitch
          origin: {xyz: [0, 0, -0.2005], rpy_deg: [0, 0, 0]}
          axis: [0, 1, 0]
        - name: r_ankle_roll
          origin: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}
          axis: [-1, 0, 0]
      foot: {xyz: [0, 0, -0.0645], radius: 0.0}   # the sole frame's origin

# What differs from HyQ's defaults (docs/tuning.md, "Defaults that were made for HyQ"), and why:
# the robot and its sensors, not this log's ground truth.
estimator:
  # nominal_dt_s is left out: the IMU's period is taken from the data (the log's 100 Hz).
  max_dt_s: 0.05                 # s: five periods at 100 Hz
  imu_noise:
    preset: xsens_mti_600        # an Xsens MTi on root_link (the data sheet's figures)
  init:
    # A humanoid that balances is never as still as a quadruped on four feet: its base sways by
    # a few cm/s while standing (the MEMS accelerometer's own noise at 100 Hz is 6e-3 m/s^2; the
    # sway's accelerations stay well below 1 m/s^2).
    max_accel_std: 1.0               # m/s^2
    max_gyro_std: 0.05               # rad/s
    level_mount_from_feet: false     # needs three point feet; a biped stands on two soles
  contact:
    force_source: foot_sensor        # the feet's six-axis force/torque sensors (contacts.csv)
    model: logistic                  # p = 0.5 at 100 N: 31 % of the robot's weight (324 N)
    beta0: -6.0
    beta1: 0.06
    impact_force_rate: 4000.0        # N/s: a tenth of HyQ's, for a robot of a third of its mass
                                     # sampled ten times slower
  leg_odometry:
    # The point of the sole that leg odometry holds still is the sole frame's origin; a flat
    # foot rolls about its heel and toe while in contact (iCub's sole is about 14 cm long: at
    # 1 rad/s of roll its origin moves at up to 7 cm/s).
    sigma0: 0.07                     # m/s
    # The logged joint velocities under-read the encoders' motion (0.72-0.96 of the position
    # travel, ../shared/data/icub_walking/README.md): the positions, differentiated.
    joint_velocity_source: differentiated
    max_speed: 1.5                   # m/s: a walking humanoid
