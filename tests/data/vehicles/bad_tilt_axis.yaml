# Bad vehicle file for tests/unit/model: a zero tilt axis (rotors[0].tilt_axis_frd).
# Otherwise valid, so this is the one error the loader must report.
name: bad-fixture
mass_kg: 2.0
inertia_kg_m2: {xx: 0.03, yy: 0.03, zz: 0.05}
thrust_curve_factor: 1.0
geofence: {min_ned_m: [-5, -5, -3], max_ned_m: [5, 5, 0.5]}
rotor_defaults:
  k_T_n_per_rad2_s2: 8.5e-6
  k_Q_over_k_T_m: 0.016
  thrust_max_n: 13.0
  thrust_min_n: 0.5
  tilt_min_deg: -40
  tilt_max_deg: 40
  motor_tau_up_s: 0.0125
  motor_tau_down_s: 0.025
  servo_rate_max_rad_s: 20.94
rotors:
  - {position_frd_m: [0.18, 0.18, 0], spin: ccw, motor_output: 0, servo_output: 0,
     tilt_axis_frd: [0, 0, 0]}
  - {position_frd_m: [-0.18, -0.18, 0], spin: ccw, motor_output: 1, servo_output: 1}
  - {position_frd_m: [0.18, -0.18, 0], spin: cw, motor_output: 2, servo_output: 2}
  - {position_frd_m: [-0.18, 0.18, 0], spin: cw, motor_output: 3, servo_output: 3}
