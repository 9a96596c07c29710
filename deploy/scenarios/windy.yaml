# A steady 1 N breeze from the north with gusts, a side push at 6 s and a yaw kick at 9 s.
wind: {force_ned_n: [-1.0, 0, 0]}
gusts: {sigma_n: 0.5, time_constant_s: 2.0}
pulses:
  - {t_s: 6.0, duration_s: 0.3, force_ned_n: [0, 3.0, 0]}
  - {t_s: 9.0, duration_s: 0.2, torque_frd_nm: [0, 0, 0.3]}
