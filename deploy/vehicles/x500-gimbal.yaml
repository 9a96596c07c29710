# Holybro X500 with four gimballed rotors (Cristobal et al., "Gimballed Rotor Mechanism for
# Omnidirectional Quadrotors"). Values from the design notes, section 6, X500 gimbal parameters.
#
# This file is also the reference for the vehicle file format (loader: lib/model).
#   Units: SI, with the unit in the key name; angles in degrees (_deg), turned into radians on
#   load. Frames: body FRD (x forward, y right, z down), world NED.
#   Unknown keys are errors, so a typo cannot silently fall back to a default.
#
#   name                           required  letters, digits, _ - .
#   mass_kg                        required  > 0
#   inertia_kg_m2                  required  about the centre of mass: {xx, yy, zz} with optional
#                                            xy, xz, yz (tensor entries, J_xy = -sum(m x y), as
#                                            URDF's ixy), or three rows [[..], [..], [..]];
#                                            symmetric positive definite
#   com_offset_frd_m               optional  centre of mass minus body origin, default [0, 0, 0]
#   drag_translational_n_s_per_m   optional  A_T: [ax, ay, az] diagonal or three rows, default 0
#   drag_rotational_n_m_s_per_rad  optional  A_R: the same form, default 0
#   thrust_curve_factor            required  PX4 THR_MDL_FAC in [0, 1]; set the Pixhawk to it
#   tilt_thrust_loss_per_rad       optional  fraction of thrust lost per rad of |tilt|, default 0
#   geofence                       required  {min_ned_m: [x, y, z], max_ned_m: [x, y, z]}
#   rotor_defaults                 optional  any shared rotor key below; a rotor entry overrides it
#   rotors                         required  4 to 8 entries; list order is the rotor numbering
#
#   Per rotor (in each entry, or in rotor_defaults where marked *):
#   position_frd_m        required  [x, y, z] from the body origin
#   spin                  required  ccw (+1) or cw (-1), seen from above. +1 is the s_i of
#                                   tau_i = r_i x f_i - s_i (k_Q/k_T) f_i: a ccw rotor's drag
#                                   yaws the body nose-right. Same sign as PX4's CA_ROTORn_KM.
#   tilt_axis_frd         optional  gimbal tilt axis, in the x-y plane, normalised on load;
#                                   default: along the arm, from the body origin to the rotor.
#                                   Positive tilt turns the rotor right-handed about it.
#   motor_output          required  PX4 ActuatorMotors.control index, 0..11, unique
#   servo_output          required  PX4 ActuatorServos.control index, 0..7, unique
#   k_T_n_per_rad2_s2     required* T = k_T Omega^2, > 0
#   k_Q_over_k_T_m        required* drag torque / thrust, in (0, 1]
#   thrust_max_n          required* > thrust_min_n
#   thrust_min_n          required* >= 0 (motor idle)
#   tilt_min_deg          required* within [-90, 0]
#   tilt_max_deg          required* within [0, 90]
#   motor_tau_up_s        required* first-order motor lag speeding up, in (0, 1]
#   motor_tau_down_s      required* ... slowing down, in (0, 1]
#   servo_rate_max_rad_s  required* > 0
#   servo_tau_s           optional* first-order servo lag within [0, 1], default 0 (none)
#   servo_trim_deg        optional* within [-20, 20], default 0
#   servo_direction       optional* +1 or -1, default +1; the servo is commanded
#                                   servo_direction * (tilt + servo_trim)

name: x500-gimbal
mass_kg: 2.045  # paper's bill of materials
# PX4 gz x500 (0.0217, 0.0217, 0.040) plus 4 x 55 g gimbals at the arm tips.
inertia_kg_m2: {xx: 0.0285, yy: 0.0285, zz: 0.054}
# The paper identified no drag; the simulator adds A_T and A_R when a test asks for them.

# With T = k_T Omega^2 and ESC speed linear in the command, PX4 must take the square root of the
# thrust: factor 1. Lower it after a thrust-stand measurement of the real ESCs.
thrust_curve_factor: 1.0

# A lab flight volume: +-5 m around the origin, from 3 m above the floor (NED z = -3) to
# 0.5 m below the origin, which leaves room for ground contact when the origin is on the floor.
geofence:
  min_ned_m: [-5.0, -5.0, -3.0]
  max_ned_m: [5.0, 5.0, 0.5]

rotor_defaults:
  k_T_n_per_rad2_s2: 8.54858e-6  # PX4 gz x500 motorConstant; Omega_max ~ 1233 rad/s at 13 N
  k_Q_over_k_T_m: 0.016          # PX4 gz x500 momentConstant
  thrust_max_n: 13.0             # the gimbal is sized for it (paper, CLR-1)
  thrust_min_n: 0.5              # motor idle (assumption)
  tilt_min_deg: -40.0            # mechanism range (paper)
  tilt_max_deg: 40.0
  motor_tau_up_s: 0.0125         # PX4 gz x500
  motor_tau_down_s: 0.025
  servo_rate_max_rad_s: 20.94    # SAVOX SV-1232MG at 7.4 V
  servo_tau_s: 0.0               # the paper treats the servo as instantaneous; rate limit stays

# The paper's (and PX4's quad-X) numbering, 500 mm wheelbase: arm 0.25 m at 45 degrees, so
# |x| = |y| = 0.25 * sqrt(2) / 2. The paper gives its rotor frames as R_z(315, 135, 45, 225 deg)
# in a z-up frame; its moment equation (rotor 1 enters tau_x and tau_y negatively) places them
# at FRD azimuths 45, 225, 315, 135 deg. Its Omega_{1,2} > 0 are the ccw pair: diagonal pairs
# spin the same way.
rotors:
  - position_frd_m: [0.176776695, 0.176776695, 0.0]    # rotor 1: front-right
    spin: ccw
    motor_output: 0
    servo_output: 0
  - position_frd_m: [-0.176776695, -0.176776695, 0.0]  # rotor 2: rear-left
    spin: ccw
    motor_output: 1
    servo_output: 1
  - position_frd_m: [0.176776695, -0.176776695, 0.0]   # rotor 3: front-left
    spin: cw
    motor_output: 2
    servo_output: 2
  - position_frd_m: [-0.176776695, 0.176776695, 0.0]   # rotor 4: rear-right
    spin: cw
    motor_output: 3
    servo_output: 3
