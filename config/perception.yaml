# legato-perception on the perception computer (docs/visual_odometry.md). The link section is the
# same as legato's (docs/config.md); this end's source_id defaults to 2.
link:
  enabled: true
  bind_address: 0.0.0.0
  bind_port: 17001
  peer_address: 10.0.0.1       # the control computer running legato
  peer_port: 17000
  key_file: link.key           # the same key as legato's (legato keygen link.key), mode 0600
  auth: blake2b

vo:                            # the VO's tuning; every key is optional (docs/visual_odometry.md)
  target_features: 1500
  window_s: 2.5                # the N-frame window of paper eq. 6 (N ~ 2-3 s)
  min_inliers: 25
  keyframe_min_inliers: 40

aicp:                          # AICP's tuning; every key is optional (docs/aicp.md)
  # The success tests' alpha (paper eq. 7-9) at 1.5 range sigmas of the LIDAR: the simulated
  # Hokuyo's sigma is 1 cm (its data sheet's bound; legato-sim run sets the same). The paper set
  # 1 cm, the default, for its own Hokuyo.
  alpha_m: 0.015

# The Multisense SL on HyQ's front, looking 15 deg down (the simulated robot's). Without this
# key a recorded sequence's own mounting is used (legato and EuRoC layouts).
camera_in_base:
  xyz: [0.45, 0.035, 0.1]
  rpy_deg: [-105.0, 0.0, -90.0]
