# A calm room with DESIGN.md §6's sensors: every default, written out.
physics: {dt_s: 0.001, com_offset: true, tilt_thrust_loss: true, lateral_drag_torque: true}
initial: {position_ned_m: [0, 0, 0], yaw_deg: 0}
imu: {rate_hz: 1000}
mocap: {rate_hz: 120, latency_s: 0.0055, position_sigma_m: 0.0005, attitude_sigma_deg: 0.1}
