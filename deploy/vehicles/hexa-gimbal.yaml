# A gimballed hexarotor: six single-axis gimbals on a 600 mm hexagonal frame. No such vehicle
# has flown; it is a plausible airframe that shows the stack takes any rotor count from the
# vehicle file. The format is described in x500-gimbal.yaml.

name: hexa-gimbal
mass_kg: 3.1
inertia_kg_m2: {xx: 0.065, yy: 0.065, zz: 0.12}
# Assumed small linear drag (not identified), so files with drag terms are exercised.
drag_translational_n_s_per_m: [0.25, 0.25, 0.4]
drag_rotational_n_m_s_per_rad: [0.004, 0.004, 0.006]

thrust_curve_factor: 0.5
# Assumed: neighbouring rotors are only 60 degrees apart, so a tilted rotor's wash reaches its
# neighbour sooner than on the X500.
tilt_thrust_loss_per_rad: 0.05

geofence:
  min_ned_m: [-5.0, -5.0, -3.0]
  max_ned_m: [5.0, 5.0, 0.5]

rotor_defaults:
  k_T_n_per_rad2_s2: 1.2e-5  # 13-inch propellers; Omega_max ~ 1118 rad/s at 15 N
  k_Q_over_k_T_m: 0.02
  thrust_max_n: 15.0
  thrust_min_n: 0.6
  tilt_min_deg: -30.0        # the neighbouring propellers limit the swing
  tilt_max_deg: 30.0
  motor_tau_up_s: 0.02
  motor_tau_down_s: 0.04
  servo_rate_max_rad_s: 12.0
  servo_tau_s: 0.02

# Arm 0.3 m. Numbered clockwise seen from above, starting front-right: rotor k sits at FRD
# azimuth 30 + 60 (k - 1) degrees (from +x towards +y). Spin alternates around the ring.
# The servos of the left arms (rotors 4 to 6) are mounted mirrored.
rotors:
  - position_frd_m: [0.259807621, 0.15, 0.0]    # rotor 1: front-right, 30 deg
    spin: ccw
    motor_output: 0
    servo_output: 0
  - position_frd_m: [0.0, 0.3, 0.0]             # rotor 2: right, 90 deg
    spin: cw
    motor_output: 1
    servo_output: 1
    servo_trim_deg: 1.5                         # measured zero offset of this gimbal
  - position_frd_m: [-0.259807621, 0.15, 0.0]   # rotor 3: rear-right, 150 deg
    spin: ccw
    motor_output: 2
    servo_output: 2
  - position_frd_m: [-0.259807621, -0.15, 0.0]  # rotor 4: rear-left, 210 deg
    spin: cw
    motor_output: 3
    servo_output: 3
    servo_direction: -1
  - position_frd_m: [0.0, -0.3, 0.0]            # rotor 5: left, 270 deg
    spin: ccw
    motor_output: 4
    servo_output: 4
    servo_direction: -1
  - position_frd_m: [0.259807621, -0.15, 0.0]   # rotor 6: front-left, 330 deg
    spin: cw
    motor_output: 5
    servo_output: 5
    servo_direction: -1
