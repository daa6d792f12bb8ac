# A made-up hexapod with 6 revolute joints per leg (not a real robot): a test fixture for the
# kinematics with the most joints the estimator supports (kMaxLegs = kMaxJointsPerLeg = 6).
# Every kind of axis appears (x, y, z and one oblique, non-unit axis [1, 1, 0] that the loader
# normalises), joint frames are rotated (non-zero rpy_deg), the right legs have mirrored drives
# (sign -1) and some joints have encoder offsets. The IMU is mounted upside down and turned.
# Format: see config/hyq.yaml (SI units, angles in degrees, poses as URDF origins).
# No estimator section: every estimator parameter keeps its default (params.hpp).

robot:
  name: hexapod_6x6
  total_mass: 18.0            # kg: ~9 kg body + 6 legs of ~1.5 kg

  # Upside down (roll 180 deg) and turned by 90 deg about z, 5 cm above the base origin.
  imu: {xyz: [0.02, -0.01, 0.05], rpy_deg: [180, 0, 90]}

  # Hips on a hexagon: front and rear pairs at x = +-0.25 m, y = +-0.15 m, the middle pair at
  # y = +-0.20 m. The first joint's frame is yawed so that its x axis points out of the body.
  # Chain of every leg (lengths along the leg's x axis):
  #   J1 coxa yaw    axis z                    at the hip
  #   J2 coxa pitch  axis y,  0.06 m out
  #   J3 hip roll    axis x,  0.05 m out,  frame rolled 10 deg
  #   J4 femur pitch axis y,  0.20 m out,  frame pitched 15 deg
  #   J5 tibia       axis [1, 1, 0] (oblique, normalised to [0.7071, 0.7071, 0]), 0.25 m out,
  #                  frame pitched -20 deg and yawed 5 deg
  #   J6 ankle       axis z,  0.12 m out,  frame rolled 90 deg
  #   foot 0.10 m beyond J6 along its x axis, radius 0.015 m.
  legs:
    - name: L1                                  # left front
      nominal_q_deg: [0, 20, 0, -45, 30, 0]
      joints:
        - name: coxa_yaw
          origin: {xyz: [0.25, 0.15, 0.0], rpy_deg: [0, 0, 45]}
          axis: [0, 0, 1]
          sign: 1
          link: {mass: 0.30, com: [0.03, 0.0, 0.0]}
        - name: coxa_pitch
          origin: {xyz: [0.06, 0.0, 0.0]}
          axis: [0, 1, 0]
          sign: 1
          offset_deg: 5
          link: {mass: 0.15, com: [0.025, 0.0, 0.0]}
        - name: hip_roll
          origin: {xyz: [0.05, 0.0, 0.0], rpy_deg: [10, 0, 0]}
          axis: [1, 0, 0]
          link: {mass: 0.20, com: [0.02, 0.0, 0.0]}
        - name: femur_pitch
          origin: {xyz: [0.20, 0.0, 0.0], rpy_deg: [0, 15, 0]}
          axis: [0, 1, 0]
          sign: 1
          link: {mass: 0.40, com: [0.10, 0.0, 0.0]}
        - name: tibia
          origin: {xyz: [0.25, 0.0, 0.0], rpy_deg: [0, -20, 5]}
          axis: [1, 1, 0]                       # oblique, not unit length: normalised on load
          offset_deg: -10
          link: {mass: 0.30, com: [0.12, 0.0, 0.0]}
        - name: ankle
          origin: {xyz: [0.12, 0.0, 0.0], rpy_deg: [90, 0, 0]}
          axis: [0, 0, 1]
          sign: 1
          link: {mass: 0.10, com: [0.05, 0.0, 0.0]}
      foot: {xyz: [0.10, 0.0, 0.0], radius: 0.015}

    - name: L2                                  # left middle
      nominal_q_deg: [0, 20, 0, -45, 30, 0]
      joints:
        - name: coxa_yaw
          origin: {xyz: [0.0, 0.2, 0.0], rpy_deg: [0, 0, 90]}
          axis: [0, 0, 1]
          sign: 1
          link: {mass: 0.30, com: [0.03, 0.0, 0.0]}
        - name: coxa_pitch
          origin: {xyz: [0.06, 0.0, 0.0]}
          axis: [0, 1, 0]
          sign: 1
          offset_deg: 5
          link: {mass: 0.15, com: [0.025, 0.0, 0.0]}
        - name: hip_roll
          origin: {xyz: [0.05, 0.0, 0.0], rpy_deg: [10, 0, 0]}
          axis: [1, 0, 0]
          link: {mass: 0.20, com: [0.02, 0.0, 0.0]}
        - name: femur_pitch
          origin: {xyz: [0.20, 0.0, 0.0], rpy_deg: [0, 15, 0]}
          axis: [0, 1, 0]
          sign: 1
          link: {mass: 0.40, com: [0.10, 0.0, 0.0]}
        - name: tibia
          origin: {xyz: [0.25, 0.0, 0.0], rpy_deg: [0, -20, 5]}
          axis: [1, 1, 0]                       # oblique, not unit length: normalised on load
          offset_deg: -10
          link: {mass: 0.30, com: [0.12, 0.0, 0.0]}
        - name: ankle
          origin: {xyz: [0.12, 0.0, 0.0], rpy_deg: [90, 0, 0]}
          axis: [0, 0, 1]
          sign: 1
          link: {mass: 0.10, com: [0.05, 0.0, 0.0]}
      foot: {xyz: [0.10, 0.0, 0.0], radius: 0.015}

    - name: L3                                  # left rear
      nominal_q_deg: [0, 20, 0, -45, 30, 0]
      joints:
        - name: coxa_yaw
          origin: {xyz: [-0.25, 0.15, 0.0], rpy_deg: [0, 0, 135]}
          axis: [0, 0, 1]
          sign: 1
          link: {mass: 0.30, com: [0.03, 0.0, 0.0]}
        - name: coxa_pitch
          origin: {xyz: [0.06, 0.0, 0.0]}
          axis: [0, 1, 0]
          sign: 1
          offset_deg: 5
          link: {mass: 0.15, com: [0.025, 0.0, 0.0]}
        - name: hip_roll
          origin: {xyz: [0.05, 0.0, 0.0], rpy_deg: [10, 0, 0]}
          axis: [1, 0, 0]
          link: {mass: 0.20, com: [0.02, 0.0, 0.0]}
        - name: femur_pitch
          origin: {xyz: [0.20, 0.0, 0.0], rpy_deg: [0, 15, 0]}
          axis: [0, 1, 0]
          sign: 1
          link: {mass: 0.40, com: [0.10, 0.0, 0.0]}
        - name: tibia
          origin: {xyz: [0.25, 0.0, 0.0], rpy_deg: [0, -20, 5]}
          axis: [1, 1, 0]                       # oblique, not unit length: normalised on load
          offset_deg: -10
          link: {mass: 0.30, com: [0.12, 0.0, 0.0]}
        - name: ankle
          origin: {xyz: [0.12, 0.0, 0.0], rpy_deg: [90, 0, 0]}
          axis: [0, 0, 1]
          sign: 1
          link: {mass: 0.10, com: [0.05, 0.0, 0.0]}
      foot: {xyz: [0.10, 0.0, 0.0], radius: 0.015}

    - name: R1                                  # right front
      nominal_q_deg: [0, 20, 0, -45, 30, 0]
      joints:
        - name: coxa_yaw
          origin: {xyz: [0.25, -0.15, 0.0], rpy_deg: [0, 0, -45]}
          axis: [0, 0, 1]
          sign: -1
          link: {mass: 0.30, com: [0.03, 0.0, 0.0]}
        - name: coxa_pitch
          origin: {xyz: [0.06, 0.0, 0.0]}
          axis: [0, 1, 0]
          sign: -1
          offset_deg: -5
          link: {mass: 0.15, com: [0.025, 0.0, 0.0]}
        - name: hip_roll
          origin: {xyz: [0.05, 0.0, 0.0], rpy_deg: [10, 0, 0]}
          axis: [1, 0, 0]
          link: {mass: 0.20, com: [0.02, 0.0, 0.0]}
        - name: femur_pitch
          origin: {xyz: [0.20, 0.0, 0.0], rpy_deg: [0, 15, 0]}
          axis: [0, 1, 0]
          sign: -1
          link: {mass: 0.40, com: [0.10, 0.0, 0.0]}
        - name: tibia
          origin: {xyz: [0.25, 0.0, 0.0], rpy_deg: [0, -20, 5]}
          axis: [1, 1, 0]                       # oblique, not unit length: normalised on load
          offset_deg: -10
          link: {mass: 0.30, com: [0.12, 0.0, 0.0]}
        - name: ankle
          origin: {xyz: [0.12, 0.0, 0.0], rpy_deg: [90, 0, 0]}
          axis: [0, 0, 1]
          sign: -1
          link: {mass: 0.10, com: [0.05, 0.0, 0.0]}
      foot: {xyz: [0.10, 0.0, 0.0], radius: 0.015}

    - name: R2                                  # right middle
      nominal_q_deg: [0, 20, 0, -45, 30, 0]
      joints:
        - name: coxa_yaw
          origin: {xyz: [0.0, -0.2, 0.0], rpy_deg: [0, 0, -90]}
          axis: [0, 0, 1]
          sign: -1
          link: {mass: 0.30, com: [0.03, 0.0, 0.0]}
        - name: coxa_pitch
          origin: {xyz: [0.06, 0.0, 0.0]}
          axis: [0, 1, 0]
          sign: -1
          offset_deg: -5
          link: {mass: 0.15, com: [0.025, 0.0, 0.0]}
        - name: hip_roll
          origin: {xyz: [0.05, 0.0, 0.0], rpy_deg: [10, 0, 0]}
          axis: [1, 0, 0]
          link: {mass: 0.20, com: [0.02, 0.0, 0.0]}
        - name: femur_pitch
          origin: {xyz: [0.20, 0.0, 0.0], rpy_deg: [0, 15, 0]}
          axis: [0, 1, 0]
          sign: -1
          link: {mass: 0.40, com: [0.10, 0.0, 0.0]}
        - name: tibia
          origin: {xyz: [0.25, 0.0, 0.0], rpy_deg: [0, -20, 5]}
          axis: [1, 1, 0]                       # oblique, not unit length: normalised on load
          offset_deg: -10
          link: {mass: 0.30, com: [0.12, 0.0, 0.0]}
        - name: ankle
          origin: {xyz: [0.12, 0.0, 0.0], rpy_deg: [90, 0, 0]}
          axis: [0, 0, 1]
          sign: -1
          link: {mass: 0.10, com: [0.05, 0.0, 0.0]}
      foot: {xyz: [0.10, 0.0, 0.0], radius: 0.015}

    - name: R3                                  # right rear
      nominal_q_deg: [0, 20, 0, -45, 30, 0]
      joints:
        - name: coxa_yaw
          origin: {xyz: [-0.25, -0.15, 0.0], rpy_deg: [0, 0, -135]}
          axis: [0, 0, 1]
          sign: -1
          link: {mass: 0.30, com: [0.03, 0.0, 0.0]}
        - name: coxa_pitch
          origin: {xyz: [0.06, 0.0, 0.0]}
          axis: [0, 1, 0]
          sign: -1
          offset_deg: -5
          link: {mass: 0.15, com: [0.025, 0.0, 0.0]}
        - name: hip_roll
          origin: {xyz: [0.05, 0.0, 0.0], rpy_deg: [10, 0, 0]}
          axis: [1, 0, 0]
          link: {mass: 0.20, com: [0.02, 0.0, 0.0]}
        - name: femur_pitch
          origin: {xyz: [0.20, 0.0, 0.0], rpy_deg: [0, 15, 0]}
          axis: [0, 1, 0]
          sign: -1
          link: {mass: 0.40, com: [0.10, 0.0, 0.0]}
        - name: tibia
          origin: {xyz: [0.25, 0.0, 0.0], rpy_deg: [0, -20, 5]}
          axis: [1, 1, 0]                       # oblique, not unit length: normalised on load
          offset_deg: -10
          link: {mass: 0.30, com: [0.12, 0.0, 0.0]}
        - name: ankle
          origin: {xyz: [0.12, 0.0, 0.0], rpy_deg: [90, 0, 0]}
          axis: [0, 0, 1]
          sign: -1
          link: {mass: 0.10, com: [0.05, 0.0, 0.0]}
      foot: {xyz: [0.10, 0.0, 0.0], radius: 0.015}
