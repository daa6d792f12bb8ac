# iCub (iCubGenova04), IIT's humanoid: the robot of the real walking log in
# ../shared/data/icub_walking (docs/new_robot.md works through it). Check it with
# `legato-config-check config/examples/icub.yaml`.
#
# The robot: section below was written by
#   legato-urdf ../shared/data/icub_walking/iCubGenova04.urdf --base root_link \
#     --imu root_link_imu_frame --leg left=l_sole --leg right=r_sole --contact flat
# from the URDF the log was recorded with (base root_link: x backward, y right, z up; the
# force/torque sensor frames folded into the joints; each foot the sole frame, a flat sole).
# The robot: section of iCub, written by legato-urdf from ../shared/data/icub_walking/iCubGenova04.urdf
# (base link root_link, IMU link root_link_imu_frame). Fixed joints are folded into the next moving joint's origin and their links' mass
# into the moving link's. Rotations are rpy in radians, URDF's convention.
# - leg left: foot l_sole: a flat sole at the link's frame (as asked)
# - leg right: foot r_sole: a flat sole at the link's frame (as asked)
robot:
  name: iCub
  total_mass: 33.0766367   # kg, every link of the URDF
  imu: {xyz: [0.085155, -0.011, -0.112309], rpy: [-2.09439521059, -5.551115123125783e-17, -1.57079632679]}   # root_link_imu_frame
  legs:
    - name: left
      joints:
        - name: l_hip_pitch
          origin: {xyz: [0.0064515, -0.026, -0.119913], rpy: [0, 0, 3.1415926535895866]}
          axis: [-2.22044604925e-16, -1, 0]
          link: {mass: 0.919725, com: [-0.0005108, 0.0380923, -8.3e-05]}
        - name: l_hip_roll
          origin: {xyz: [0, 0.0441, 0]}
          axis: [1, 0, 2.22044604925e-16]
          link: {mass: 0.547318, com: [-0.0014388310693235012, 5.017227863915963e-05, -0.05303836240357524]}
        - name: l_hip_yaw
          origin: {xyz: [-0.0008575, 2.978252742387088e-15, -0.0887]}
          axis: [0, 2.22044604925e-16, 1]
          link: {mass: 1.8084, com: [0.0033868, 0.0001018, -0.078916]}
        - name: l_knee
          origin: {xyz: [0, 0, -0.145825]}
          axis: [-2.22044604925e-16, -1, 0]
          link: {mass: 1.4724, com: [0.0009997, 0.0034969, -0.088567]}
        - name: l_ankle_pitch
          origin: {xyz: [0, 0, -0.2005]}
          axis: [2.22044604925e-16, 1, 0]
          link: {mass: 0.6798, com: [0.015153000000000002, 0.0009021000000000001, 4.2e-05]}
        - name: l_ankle_roll
          origin: {xyz: [0, 0, 0]}
          axis: [1, 0, 2.22044604925e-16]
          link: {mass: 0.650453, com: [0.01807687919480731, 0.00316044889915168, -0.05064509075674887]}
      foot: {xyz: [0, 8.272924284408578e-16, -0.0645], contact: flat}   # l_sole
    - name: right
      joints:
        - name: r_hip_pitch
          origin: {xyz: [0.0064515, 0.026, -0.119913], rpy: [0, 0, 3.1415926535895866]}
          axis: [-2.22044604925e-16, -1, 0]
          link: {mass: 0.919978, com: [-0.0005145, -0.0380753, -7.1e-05]}
        - name: r_hip_roll
          origin: {xyz: [0, -0.0441, 0]}
          axis: [-1, 0, -2.22044604925e-16]
          link: {mass: 0.544573, com: [-0.0012838766986244267, 6.811558982949798e-05, -0.05325958065860774]}
        - name: r_hip_yaw
          origin: {xyz: [-0.0008575, 2.978252742387088e-15, -0.0887]}
          axis: [0, -2.22044604925e-16, -1]
          link: {mass: 1.8035, com: [0.0033998999999999995, -2.91e-05, -0.078954]}
        - name: r_knee
          origin: {xyz: [0, 0, -0.145825]}
          axis: [-2.22044604925e-16, -1, 0]
          link: {mass: 1.472, com: [0.0012363, -0.0035131, -0.088794]}
        - name: r_ankle_pitch
          origin: {xyz: [0, 0, -0.2005]}
          axis: [2.22044604925e-16, 1, 0]
          link: {mass: 0.6803, com: [0.0151436, -0.0008686, 4.2e-05]}
        - name: r_ankle_roll
          origin: {xyz: [0, 0, 0]}
          axis: [-1, 0, -2.22044604925e-16]
          link: {mass: 0.6503509999999999, com: [0.018035716293355437, -0.0031658462005902874, -0.050653735702721185]}
      foot: {xyz: [0, 8.272924284408578e-16, -0.0645], contact: flat}   # r_sole

# What differs from HyQ's defaults (docs/tuning.md, "Defaults that were made for HyQ"), and why:
# the robot and its sensors, not this log's ground truth.
estimator:
  # nominal_dt_s is left out: the IMU's period is taken from the data (the log's 100 Hz).
  max_dt_s: 0.05                 # s: five periods at 100 Hz
  imu_noise:
    preset: xsens_mti_600        # an Xsens MTi on root_link (the data sheet's figures)
  init:
    # A humanoid that balances is never as still as a quadruped on four feet: its base sways
    # while it stands. Standing is what its feet say: both soles loaded and their distance
    # unchanged (to max_feet_motion_m, 2 cm) for the whole window; the IMU's spread is not tested.
    standing: feet
    max_gyro_std: 0.05               # rad/s
    level_mount_from_feet: true      # from the soles' plane (a biped on two flat feet)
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
    # 1 rad/s of roll its origin moves at up to 7 cm/s). A sole turning faster than
    # sole_max_rate (0.5 rad/s, the default for flat feet) does not vote.
    sigma0: 0.07                     # m/s
    # The logged joint velocities under-read the encoders' motion (0.72-0.96 of the position
    # travel, ../shared/data/icub_walking/README.md): the positions, differentiated.
    joint_velocity_source: differentiated
    max_speed: 1.5                   # m/s: a walking humanoid
