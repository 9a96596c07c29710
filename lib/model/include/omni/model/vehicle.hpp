#pragma once

// The vehicle as its file describes it: geometry, rotors, actuator limits and the PX4 output
// mapping. Everything downstream (effectiveness matrix, simulator, allocator, HALs) takes
// rotor numbering and geometry from here, never from code (DESIGN §2).
//
// Conventions (DESIGN §2, §6): SI units, angles in radians, body frame FRD with its origin at
// the geometric centre the rotor positions are measured from. The rotor's neutral thrust axis
// is -z (up). The file format is described in deploy/vehicles/x500-gimbal.yaml.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omni/model/vehicle_file_error.hpp"

namespace omni::model {

// The wire contract's per-rotor arrays hold 8 entries; PX4's ActuatorServos also has 8.
inline constexpr int kMaxRotors = 8;
// Fewer than 4 gimballed rotors cannot produce an arbitrary 6-DOF wrench.
inline constexpr int kMinRotors = 4;
// Array lengths of px4_msgs ActuatorMotors.control and ActuatorServos.control (PX4 1.16).
inline constexpr int kPx4MotorOutputs = 12;
inline constexpr int kPx4ServoOutputs = 8;

struct RotorSpec {
  Eigen::Vector3d position_frd_m = Eigen::Vector3d::Zero();

  // Unit vector along the arm, outwards: the gimbal's tilt axis, in the body x-y plane.
  // A tilt beta > 0 is a right-handed rotation of the rotor about this axis, so the thrust
  // direction is cos(beta) * (-e_z) + sin(beta) * t with t = e_z x tilt_axis_frd
  // (for the front-right X500 rotor, positive tilt pushes towards the rear-right).
  Eigen::Vector3d tilt_axis_frd = Eigen::Vector3d::UnitX();

  // Spin direction s_i, as used in tau_i = r_i x f_i - s_i (k_Q/k_T) f_i (design notes §6).
  // +1: the propeller turns counter-clockwise seen from above (looking down, along +z_FRD);
  //     its angular velocity points along the thrust, so its drag reacts on the body as
  //     -(k_Q/k_T) f_i: with thrust up that is a positive (nose-right) yaw torque about +z_FRD.
  // -1: clockwise seen from above; the reaction is a nose-left yaw torque.
  // Same sign as PX4's CA_ROTORn_KM, and +1 are the paper's rotors with Omega > 0 (1 and 2).
  int spin = 1;

  double k_T_n_per_rad2_s2 = 0.0;  // T = k_T * Omega^2, N/(rad/s)^2
  double k_Q_over_k_T_m = 0.0;     // drag torque Q = (k_Q/k_T) * T
  double thrust_max_n = 0.0;
  double thrust_min_n = 0.0;  // motor idle; 0 <= thrust_min_n < thrust_max_n
  // Both tilt ranges include zero, because PX4's fallback flies with the tilts neutral.
  double tilt_min_rad = 0.0;  // in [-pi/2, 0]
  double tilt_max_rad = 0.0;  // in [0, pi/2]
  // First-order thrust lag, speeding up and slowing down.
  double motor_tau_up_s = 0.0;
  double motor_tau_down_s = 0.0;
  double servo_rate_max_rad_s = 0.0;
  double servo_tau_s = 0.0;  // first-order servo lag; 0 = none, only the rate limit

  // PX4 output indices, 0-based: motor_output into ActuatorMotors.control[],
  // servo_output into ActuatorServos.control[]. Each is unique among the vehicle's rotors.
  int motor_output = 0;
  int servo_output = 0;
  // Mechanical zero correction and mounting sense of the servo: the servo is commanded to
  // servo_direction * (tilt + servo_trim_rad).
  double servo_trim_rad = 0.0;
  int servo_direction = 1;
};

// An axis-aligned box in the world frame that the vehicle must stay inside.
struct Geofence {
  Eigen::Vector3d min_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_ned_m = Eigen::Vector3d::Zero();

  bool contains(const Eigen::Vector3d& position_ned_m) const {
    return (position_ned_m.array() >= min_ned_m.array()).all() &&
           (position_ned_m.array() <= max_ned_m.array()).all();
  }
};

struct VehicleSpec {
  std::string name;
  double mass_kg = 0.0;
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();       // about the centre of mass
  Eigen::Vector3d com_offset_frd_m = Eigen::Vector3d::Zero();    // centre of mass - body origin
  Eigen::Matrix3d drag_translational = Eigen::Matrix3d::Zero();  // A_T, N/(m/s)
  Eigen::Matrix3d drag_rotational = Eigen::Matrix3d::Zero();     // A_R, N*m/(rad/s)
  std::vector<RotorSpec> rotors;          // index i is rotor i+1 of the file's numbering
  double thrust_curve_factor = 0.0;       // PX4 THR_MDL_FAC, in [0, 1]
  double tilt_thrust_loss_per_rad = 0.0;  // fraction of thrust lost per rad of |tilt|
  Geofence geofence;

  // mass * g / N: the per-rotor thrust of a level hover with even spread and zero tilt.
  // NaN when there are no rotors.
  double hover_thrust_n() const;
};

// Reads and validates a vehicle file. Throws VehicleFileError naming the file, the field and
// the reason for the first problem found; a file that loads satisfies every documented range.
VehicleSpec load_vehicle_file(const std::filesystem::path& path);

// The same from text already in memory; origin_name_for_errors stands for the file in errors.
VehicleSpec parse_vehicle_yaml(const std::string& text, const std::string& origin_name_for_errors);

}  // namespace omni::model
