# Broken on purpose (tests of legato_config and legato-config-check): line 12 has the typo
# "axsi" for "axis".
robot:
  name: broken
  total_mass: 5.0
  imu: {xyz: [0, 0, 0]}
  legs:
    - name: A
      joints:
        - name: j1
          origin: {xyz: [0, 0, 0]}
          axsi: [1, 0, 0]
      foot: {xyz: [0, 0, -0.2]}
