# HyQ with its CAN buses behind a CAN-over-Ethernet gateway (cannelloni protocol, docs/
# can_protocols.md), here on loopback: `legato-sim play` with this file plays the gateway, so the
# whole legato pipeline (kernel receive stamp -> decode -> tick -> publish) runs and can be
# profiled on a host without CAN (docs/benchmarks.md, "Latency"). Otherwise config/hyq.yaml.
# HyQ, IIT's Hydraulic Quadruped (Semini et al., 2011; the platform of Nobili et al., RSS 2017:
# "1 m long, approximately 85 kg, 12 revolute joints"). Read by legato_config (config/loader);
# check it with `legato-config-check config/hyq.yaml`.
#
# Conventions of this file format:
#   - lengths in metres, masses in kilograms, times in seconds, forces in newtons: SI everywhere,
#     except angles, which are in degrees (keys ending in _deg); the loader turns them to radians;
#   - every pose is {xyz: [x, y, z], rpy_deg: [roll, pitch, yaw]} of a child frame in its parent
#     frame, as a URDF <origin>: R = Rz(yaw) Ry(pitch) Rx(roll); rpy_deg may be left out (zero);
#   - base frame: x forward, y left, z up, origin at the centre of the four HAA joints;
#   - each leg is a serial chain: the first joint's origin is in the base frame, every other
#     joint's origin is in the previous joint's frame, the foot in the last joint's frame;
#   - the joint frames below are those of the zero posture (leg straight down); a joint's axis is
#     in its own frame.
# Unknown keys are refused, so a typo is an error rather than a silently ignored setting.

robot:
  name: hyq
  total_mass: 86.8            # kg, whole robot including legs (paper: "approximately 85 kg")

  # The IMU is rigidly attached to the base (paper frame b): 8 cm above the base origin, axes
  # aligned with the base axes.
  imu: {xyz: [0.0, 0.0, 0.08], rpy_deg: [0, 0, 0]}

  # Four identical legs, left/right mirrored in y and front/hind in x. Every leg:
  #   HAA  hip abduction/adduction, axis x (forward), at the hip corner of the base;
  #   HFE  hip flexion/extension,   axis y (left), 0.08 m below the HAA axis;
  #   KFE  knee flexion/extension,  axis y (left), 0.35 m below HFE (upper leg);
  #   foot centre 0.346 m below KFE (lower leg), a ball of radius 0.02175 m.
  # HAA positions: +-0.3735 m in x (front/hind), +-0.207 m in y (left/right).
  # Link masses and centres of mass are APPROXIMATE (rounded values of the order of HyQ's
  # published inertial data, not measured on a robot); they only serve to remove the leg's own
  # weight from the ground reaction force, where a few hundred grams do not matter.
  # Joint signs are all +1 and offsets 0: the drives' encoders read the model angles directly.
  # nominal_q_deg is the standing posture [HAA, HFE, KFE] in degrees: front knees point backward
  # (HFE +35, KFE -70), hind knees forward (HFE -35, KFE +70), so the knees point inwards and each
  # foot stands almost under its hip, about 0.65 m below the HAA axis.
  legs:
    - name: LF                                  # left front
      nominal_q_deg: [0, 35, -70]
      joints:
        - name: HAA
          origin: {xyz: [0.3735, 0.207, 0.0], rpy_deg: [0, 0, 0]}   # in the base frame
          axis: [1, 0, 0]
          sign: 1
          offset_deg: 0
          link: {mass: 2.9, com: [0.0, 0.0, -0.04]}   # hip link (approx.)
        - name: HFE
          origin: {xyz: [0.0, 0.0, -0.08]}              # HAA -> HFE, 0.08 m
          axis: [0, 1, 0]
          sign: 1
          offset_deg: 0
          link: {mass: 2.6, com: [0.0, 0.0, -0.15]}   # upper leg (approx.)
        - name: KFE
          origin: {xyz: [0.0, 0.0, -0.35]}              # upper leg, 0.35 m
          axis: [0, 1, 0]
          sign: 1
          offset_deg: 0
          link: {mass: 0.9, com: [0.0, 0.0, -0.13]}   # lower leg (approx.)
      foot: {xyz: [0.0, 0.0, -0.346], radius: 0.02175}  # lower leg 0.346 m, in the KFE frame

    - name: RF                                  # right front
      nominal_q_deg: [0, 35, -70]
      joints:
        - name: HAA
          origin: {xyz: [0.3735, -0.207, 0.0], rpy_deg: [0, 0, 0]}
          axis: [1, 0, 0]
          sign: 1
          offset_deg: 0
          link: {mass: 2.9, com: [0.0, 0.0, -0.04]}
        - name: HFE
          origin: {xyz: [0.0, 0.0, -0.08]}
          axis: [0, 1, 0]
          sign: 1
          offset_deg: 0
          link: {mass: 2.6, com: [0.0, 0.0, -0.15]}
        - name: KFE
          origin: {xyz: [0.0, 0.0, -0.35]}
          axis: [0, 1, 0]
          sign: 1
          offset_deg: 0
          link: {mass: 0.9, com: [0.0, 0.0, -0.13]}
      foot: {xyz: [0.0, 0.0, -0.346], radius: 0.02175}

    - name: LH                                  # left hind
      nominal_q_deg: [0, -35, 70]
      joints:
        - name: HAA
          origin: {xyz: [-0.3735, 0.207, 0.0], rpy_deg: [0, 0, 0]}
          axis: [1, 0, 0]
          sign: 1
          offset_deg: 0
          link: {mass: 2.9, com: [0.0, 0.0, -0.04]}
        - name: HFE
          origin: {xyz: [0.0, 0.0, -0.08]}
          axis: [0, 1, 0]
          sign: 1
          offset_deg: 0
          link: {mass: 2.6, com: [0.0, 0.0, -0.15]}
        - name: KFE
          origin: {xyz: [0.0, 0.0, -0.35]}
          axis: [0, 1, 0]
          sign: 1
          offset_deg: 0
          link: {mass: 0.9, com: [0.0, 0.0, -0.13]}
      foot: {xyz: [0.0, 0.0, -0.346], radius: 0.02175}

    - name: RH                                  # right hind
      nominal_q_deg: [0, -35, 70]
      joints:
        - name: HAA
          origin: {xyz: [-0.3735, -0.207, 0.0], rpy_deg: [0, 0, 0]}
          axis: [1, 0, 0]
          sign: 1
          offset_deg: 0
          link: {mass: 2.9, com: [0.0, 0.0, -0.04]}
        - name: HFE
          origin: {xyz: [0.0, 0.0, -0.08]}
          axis: [0, 1, 0]
          sign: 1
          offset_deg: 0
          link: {mass: 2.6, com: [0.0, 0.0, -0.15]}
        - name: KFE
          origin: {xyz: [0.0, 0.0, -0.35]}
          axis: [0, 1, 0]
          sign: 1
          offset_deg: 0
          link: {mass: 0.9, com: [0.0, 0.0, -0.13]}
      foot: {xyz: [0.0, 0.0, -0.346], radius: 0.02175}

# Estimator tunables. The section and every key in it are optional; each value below is the
# default of rt_core/estimator/include/legato/estimator/params.hpp, written out so that a tuning
# session starts from a complete list (docs/tuning.md explains each one).
estimator:
  gravity: 9.80665               # m/s^2, magnitude of g (standard gravity); world z points up
  nominal_dt_s: 0.001            # s, IMU period (1 kHz, paper Table I); for sizing, not for dt
  max_dt_s: 0.05                 # s, IMU sample gaps above this are refused (clock jump)
  history_span_s: 10.0           # s, history kept for delayed VO/AICP corrections (re-filtering)
  bias_mode: hold                # hold: biases fixed after init (paper §V) | estimate: EKF states

  imu_noise:                     # continuous-time densities, from the data sheet or an Allan fit
    gyro_noise_density: 8.7e-5       # rad/s/sqrt(Hz), angle random walk
    accel_noise_density: 9.8e-4      # m/s^2/sqrt(Hz), velocity random walk
    gyro_bias_random_walk: 1.0e-6    # rad/s^2/sqrt(Hz)
    accel_bias_random_walk: 1.0e-5   # m/s^3/sqrt(Hz)

  imu_limits:                    # a sample beyond these is a corrupt frame and is refused
    max_angular_rate: 35.0           # rad/s (2000 deg/s, the range of common MEMS gyros)
    max_specific_force: 200.0        # m/s^2 (about 20 g)

  init:                          # start-up while standing still: gravity direction, gyro bias
    stationary_duration_s: 2.0       # s, length of the standing window
    max_gyro_std: 0.02               # rad/s, gyro std above this: not stationary, wait
    max_accel_std: 0.3               # m/s^2, accelerometer std above this: not stationary
    sigma_position: 1.0e-3           # m, initial 1-sigma of the position
    sigma_velocity: 0.05             # m/s, initial 1-sigma of the velocity
    sigma_roll_pitch_deg: 0.5729577951308232   # deg (= 0.01 rad), initial 1-sigma of roll/pitch
    sigma_yaw_deg: 0.05729577951308232         # deg (= 1e-3 rad); yaw is defined by the start
    sigma_accel_bias: 0.02           # m/s^2, initial 1-sigma of the accelerometer bias
    sigma_gyro_bias: 1.0e-3          # rad/s, initial 1-sigma of the gyro bias
    level_mount_from_feet: true      # level the IMU mount's roll/pitch from the stance feet at the
                                     # end of the window: start on level ground (docs/tuning.md)
    max_mount_correction_deg: 3.0    # deg: a feet plane tilted more from gravity is not applied
    min_feet_spread_m: 0.1           # m: the stance feet must span a plane this wide

  contact:                       # probability that a foot is in contact, from its force f_z
    model: logistic                  # logistic: p = sigma(beta0 + beta1 f_z) | schmitt: 0/1
    beta0: -6.0                      # logistic offset (Camurri et al., RA-L 2017)
    beta1: 0.06                      # 1/N, logistic slope: p = 0.5 at f_z = 100 N
    schmitt_low_n: 60.0              # N, schmitt: contact lost below this force
    schmitt_high_n: 140.0            # N, schmitt: contact made above this force
    impact_force_rate: 40000.0       # N/s, |d f_z/dt| above this marks an impact
    impact_hold_s: 0.03              # s, an impact keeps its flag this long

  leg_odometry:                  # base velocity from the stance legs (paper eq. 2)
    sigma0: 0.02                     # m/s, nominal 1-sigma of the velocity measurement
    alpha: 0.9                       # smoothing of the adaptive sigma per tick, in [0, 1]
    beta: 0.5                        # share of sigma0 in the target sigma, in [0, 1]
    impact_sigma: 0.1                # m/s added while a stance foot has an impact
    spread_gain: 1.0                 # gain on the weighted spread of the feet's velocities
    joint_velocity_noise: 0.01       # rad/s, 1-sigma of each joint velocity
    min_contact_probability: 0.2     # feet below this contact probability do not vote
    min_stance_legs: 1               # fewer voting feet than this: no update this tick
    max_speed: 3.0                   # m/s, larger combined velocities are refused
    slip_gate: 0.2                   # m/s, a foot this far from the consensus is dropped

  gating:                        # chi-squared gates on the Mahalanobis distance squared
    chi2_1dof: 10.83                 # 99.9 % quantile, 1 degree of freedom
    chi2_3dof: 16.27                 # 99.9 % quantile, 3 degrees of freedom
    chi2_4dof: 18.47                 # 99.9 % quantile, 4 degrees of freedom (AICP position + yaw)
    chi2_6dof: 22.46                 # 99.9 % quantile, 6 degrees of freedom
    max_refused_s: 0.05              # s: leg odometry refused this long in a row: forced update

  corrections:                   # delayed VO / AICP corrections, bounded re-filtering (Fig. 6)
    max_refilter_steps_per_tick: 8   # B: history entries re-filtered per tick; catch-up of a
                                     # correction d ticks old takes d / (B - 1) ticks
    future_tolerance_s: 0.05         # s, capture times later than the newest tick by more: refused
    max_in_flight: 256               # corrections held in the history at once (each stays until
                                     # its entry leaves the ring: VO 10 Hz + AICP over 10 s ~ 105)
    aicp_fusion: position_orientation  # position_orientation (6 dof) | position_yaw (4 dof)
    max_consecutive_aicp_gated: 1    # AICP poses gated this often in a row: the next is applied
                                     # without the gate (the filter drifted past its covariance)

# CAN buses and the devices on them (docs/can_protocols.md has every frame layout and key). The
# section is optional: without it the same layout is assumed (DriversConfig's default in
# drivers/include/legato/drivers/drivers_config.hpp), which the simulator plays onto vcan buses.
# HyQ itself moves its joints hydraulically; the drives below are off-the-shelf electric stand-ins
# with the same joints. A real robot lists its own buses and drives here. CAN ids may be written
# in decimal or as 0x hex.
drivers:
  buses:                         # CAN over UDP (cannelloni) on loopback: a gateway stand-in
    - {name: imu, transport: cannelloni, local: "127.0.0.1:20000", remote: "127.0.0.1:21000", fd: true}
    - {name: lf, transport: cannelloni, local: "127.0.0.1:20001", remote: "127.0.0.1:21001"}
    - {name: rf, transport: cannelloni, local: "127.0.0.1:20002", remote: "127.0.0.1:21002"}
    - {name: lh, transport: cannelloni, local: "127.0.0.1:20003", remote: "127.0.0.1:21003"}
    - {name: rh, transport: cannelloni, local: "127.0.0.1:20004", remote: "127.0.0.1:21004"}

  imu:
    bus: imu
    protocol: legato_fd          # legato_fd: legato's FD frame (FOG-grade IMU) | xsens_mti
    rate_hz: 1000                # the IMU's output rate (paper Table I: 1 kHz)
    legato_fd:
      can_id: 0x010              # 11-bit; the lowest id on its bus wins arbitration
      max_angular_rate: 35.0     # rad/s, a sample beyond this is a corrupt frame
      max_specific_force: 200.0  # m/s^2
      refuse_status_mask: 0x0F   # gyro fault, accel fault, not ready, saturated

  joints:
    protocol: mit                # mit: MIT mini-cheetah / T-Motor AK reply | canopen402
    max_age_s: 0.003             # s, a reading older than this at an IMU sample makes its leg stale
    defaults:                    # every drive below, unless it says otherwise: an AK80-9-style
      reply_can_id: 0x000        # MIT-mode drive on its joint (CubeMars AK manual 5.3), with a
                                 # torque field wide enough for HyQ (the AK80-9 itself: +-18 N m)
      reply_length: 6
      position_range_rad: [-12.5, 12.5]   # the 16-bit window at the drive output (unwrapped)
      velocity_range_rad_s: [-50, 50]     # 12 bits
      effort: torque                      # the 12-bit field is output torque (AK firmware)
      effort_range: [-300, 300]           # N m: HyQ's knee carries ~150 N m in stance
      gear_ratio: 1                       # drive turns per joint turn
      direction: 1                        # joint = direction * drive / gear_ratio + offset
      position_offset_deg: 0
    motors:                      # motor_id: byte 0 of the reply, the id commands go to
      - {leg: LF, joint: HAA, bus: lf, motor_id: 1}
      - {leg: LF, joint: HFE, bus: lf, motor_id: 2}
      - {leg: LF, joint: KFE, bus: lf, motor_id: 3}
      - {leg: RF, joint: HAA, bus: rf, motor_id: 1}
      - {leg: RF, joint: HFE, bus: rf, motor_id: 2}
      - {leg: RF, joint: KFE, bus: rf, motor_id: 3}
      - {leg: LH, joint: HAA, bus: lh, motor_id: 1}
      - {leg: LH, joint: HFE, bus: lh, motor_id: 2}
      - {leg: LH, joint: KFE, bus: lh, motor_id: 3}
      - {leg: RH, joint: HAA, bus: rh, motor_id: 1}
      - {leg: RH, joint: HFE, bus: rh, motor_id: 2}
      - {leg: RH, joint: KFE, bus: rh, motor_id: 3}

# How the `legato` binary runs its real-time thread (docs/rt_setup.md). Optional.
runtime:
  priority: 80                   # SCHED_FIFO priority of the tick (1..99; 0: SCHED_OTHER)
  cpu: -1                        # pin the tick to this CPU (isolate it: isolcpus); -1: no pinning
  lock_memory: true              # mlockall + prefault before the loop starts
  shm_name: /legato_state        # POSIX shared memory the controller reads (legato/state_client.hpp)
  watchdog_periods: 1.5          # IMU periods without a sample before the state is flagged missing
  startup_timeout_s: 5.0         # the first IMU sample must arrive within this
