# omni-estimator settings (--config deploy/estimator.yaml). Every key is optional; the values
# here are the defaults, DESIGN.md §6's sim figures, so the filter is consistent with hal-sim.
# On the real vehicle put the IMU's own noise densities (datasheet or Allan variance) here.

imu:
  gyro_noise_density_rad_s_sqrt_hz: 3.4e-4   # white noise
  gyro_bias_walk_rad_s2_sqrt_hz: 3.9e-5      # bias random walk
  accel_noise_density_m_s2_sqrt_hz: 4.0e-3
  accel_bias_walk_m_s3_sqrt_hz: 6.0e-3

mocap:
  position_sigma_m: 0.0005   # per axis
  attitude_sigma_deg: 0.1    # per body axis

initial:                     # trust given to the state at (re)initialisation, 1 sigma
  position_m: 0.01
  velocity_m_s: 1.0
  attitude_deg: 2.0
  gyro_bias_rad_s: 0.02
  accel_bias_m_s2: 0.3

filter:
  history_length: 256        # IMU steps kept for late poses: 256 ms of latency at 1 kHz
  pending_poses: 32          # poses waiting for the IMU to reach their stamp
  gate_nis: 30.0             # chi-square(6) gate on the pose innovation
  degraded_after_s: 0.05     # data time since the last fused pose -> DEGRADED
  lost_after_s: 1.0          # -> LOST; the next pose re-anchors
  init_poses: 3              # agreeing poses needed to initialise
  init_agreement_m: 0.05
  init_agreement_deg: 5.0
  reset_after_rejections: 12 # consecutive agreeing gated poses taken as a real jump
  reset_agreement_m: 0.05
  max_imu_gap_s: 0.1         # a longer IMU hole restarts the filter

limits:                      # inputs beyond these are rejected and counted
  max_gyro_rad_s: 35.0
  max_accel_m_s2: 160.0
  max_position_m: 1000.0
  quaternion_norm_tolerance: 0.001

status:
  rate_hz: 10.0              # estimator_status, in data (imu) time
  max_pose_lead_s: 0.1       # a pose stamped further ahead of the imu is refused
