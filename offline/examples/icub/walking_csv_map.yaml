# legato-import csv map for the iCub walking log (../shared/data/icub_walking/walking_front_back.csv;
# its README lists the columns). docs/offline.md walks through it:
#   legato-import csv --map offline/examples/icub/walking_csv_map.yaml \
#       ../shared/data/icub_walking/walking_front_back.csv --out /tmp/icub
description: "iCub walking front and back, 89 s at 100 Hz, Vicon truth (ami-iit/kindyn-vio)"
time: {column: time_s, unit: s}          # UNIX time in seconds
imu:                                     # the Xsens MTi on root_link, in its own frame
  gyro: [imu_gyro_x, imu_gyro_y, imu_gyro_z]
  gyro_unit: rad/s
  accel: [imu_acc_x, imu_acc_y, imu_acc_z]
  accel_unit: m/s^2
  # The Xsens's on-board filter (an estimate, not truth): orientation.csv, for the naive
  # foot-anchored odometry legato-estimate prints beside the estimator as a reference.
  orientation: {rpy: [imu_filter_rpy_roll, imu_filter_rpy_pitch, imu_filter_rpy_yaw], unit: rad}
joints:                                  # the twelve leg joints (the arms, torso and neck are
                                         # not legs: left out)
  names: [l_hip_pitch, l_hip_roll, l_hip_yaw, l_knee, l_ankle_pitch, l_ankle_roll,
          r_hip_pitch, r_hip_roll, r_hip_yaw, r_knee, r_ankle_pitch, r_ankle_roll]
  position: "{name}_pos"
  velocity: "{name}_vel"
  angle_unit: rad
feet:                                    # each foot's contact wrench (N, N m), from its F/T sensors
  left: {wrench: [lf_wrench_fx, lf_wrench_fy, lf_wrench_fz, lf_wrench_tx, lf_wrench_ty, lf_wrench_tz]}
  right: {wrench: [rf_wrench_fx, rf_wrench_fy, rf_wrench_fz, rf_wrench_tx, rf_wrench_ty, rf_wrench_tz]}
truth:                                   # Vicon: root_link in the motion-capture world
  position: [vicon_base_x, vicon_base_y, vicon_base_z]
  orientation: {rpy: [vicon_base_roll, vicon_base_pitch, vicon_base_yaw], unit: rad}
