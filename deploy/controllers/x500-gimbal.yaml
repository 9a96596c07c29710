# Controller gains, limits and mode of the X500 gimbal (vehicle file deploy/vehicles/x500-gimbal.yaml).
# Read by omni-controller (--config, default deploy/controllers/<vehicle name>.yaml).
#
# Format: nested maps; every leaf is also a run-time parameter under its dotted name, e.g.
# `omnictl param velocity.xy_p 1.5`, checked against the same range. Keys left out keep the
# built-in default (PX4's). Unknown keys, non-numbers and out-of-range values are errors that name
# the key. SI units; *_deg keys are degrees.
#
# Units of the rate gains: PX4's normalised torque. The controller multiplies the rate PID's output
# by the vehicle's per-axis torque authority, half of every rotor's thrust_max_n applied through
# the vertical columns of the effectiveness matrix (about 4.6 N m on roll and pitch, 0.42 N m on
# yaw for this vehicle), so PX4's defaults mean here what they mean on PX4.

control_mode: omni  # omni | conventional (the paper's baseline, tilts locked)

position:        # P, 1/s (MPC_XY_P, MPC_Z_P)
  xy_p: 0.95
  z_p: 1.0
velocity:        # PID to an acceleration (MPC_XY_VEL_*_ACC, MPC_Z_VEL_*_ACC)
  xy_p: 1.8
  xy_i: 0.4
  xy_d: 0.2
  z_p: 4.0
  z_i: 2.0
  z_d: 0.0
  integrator_max_m_s2: 3.0
  xy_max_m_s: 2.0
  z_up_max_m_s: 1.0
  z_down_max_m_s: 0.7
acceleration:
  tilt_max_deg: 45.0       # conventional mode and min-tilt (MPC_TILTMAX_AIR)
  # Omni mode at level attitude: what the allocator gives laterally. The controller caps it at
  # the vehicle's level envelope estimate (about 4.1 m/s^2 for this file, weakest direction).
  omni_xy_max_m_s2: 3.0
  z_up_max_m_s2: 4.0
  z_down_max_m_s2: 3.0
attitude:        # quaternion P, 1/s; PX4's yaw weight is yaw_p / roll_p
  roll_p: 6.5
  pitch_p: 6.5
  yaw_p: 2.8
  roll_rate_max_deg_s: 220.0
  pitch_rate_max_deg_s: 220.0
  yaw_rate_max_deg_s: 200.0
rate:            # PID, normalised torque per rad/s (MC_ROLLRATE_*, MC_PITCHRATE_*, MC_YAWRATE_*)
  roll: {p: 0.15, i: 0.2, d: 0.003, ff: 0.0, integrator_max: 0.3}
  pitch: {p: 0.15, i: 0.2, d: 0.003, ff: 0.0, integrator_max: 0.3}
  # PX4's yaw rate gains (0.2 / 0.1) against this vehicle's drag-torque authority (0.42 N m over
  # J_zz 0.054) give a yaw rate loop of 1.5 1/s, slower than the attitude loop above it: a 30 deg
  # yaw step overshoots by 12 deg. 1.0 / 0.5 (same I/P ratio) damps it (zeta ~ 0.8).
  yaw: {p: 1.0, i: 0.5, d: 0.0, ff: 0.0, integrator_max: 0.3}
  d_cutoff_hz: 30.0
flight:
  takeoff_height_m: 1.5
  takeoff_speed_m_s: 0.5
  land_speed_m_s: 0.4
  land_touchdown_speed_m_s: 0.15
  land_touchdown_time_s: 0.5
  mission_speed_max_m_s: 1.0
  mission_accel_max_m_s2: 1.0
failsafe:
  degraded_hold_after_s: 0.2
  degraded_land_after_s: 5.0
  fence_land_after_s: 3.0
  lost_descent_m_s: 0.3
  max_altitude_m: 3.0      # above the take-off point; the geofence box is the vehicle file's
  max_speed_m_s: 3.0
  battery_low: 0.15
  hal_timeout_s: 2.0       # data time without hal_status; 0 disables
  offboard_timeout_s: 0.5
