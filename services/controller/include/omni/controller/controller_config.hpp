#ifndef OMNI_CONTROLLER_CONTROLLER_CONFIG_HPP
#define OMNI_CONTROLLER_CONTROLLER_CONFIG_HPP

// The controller's gains, limits and flight parameters, one file per vehicle
// (deploy/controllers/<vehicle>.yaml, format described there). Every value is
// also a run-time parameter under the same dotted name ("velocity.xy_p"),
// set through CMD_SET_PARAM and validated against the same range.
//
// Units: SI. Keys ending in _deg are degrees in the file and in SET_PARAM;
// they are stored here in radians. Rate gains are PX4's: they produce a
// *normalised* torque, which the rate controller scales by the vehicle's
// per-axis torque authority (vehicle_limits.hpp), so PX4's defaults apply
// to any vehicle file as they do on PX4.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace omni::controller {

struct AxisRateGains {
  double p = 0.0;
  double i = 0.0;
  double d = 0.0;
  double ff = 0.0;
  double integrator_max = 0.3;  // normalised torque
};

struct ControllerConfig {
  std::uint8_t control_mode = 0;  // msg::CONTROL_MODE_*

  // Position P, 1/s (MPC_XY_P, MPC_Z_P).
  double pos_xy_p = 0.95;
  double pos_z_p = 1.0;
  // Velocity PID giving an acceleration (MPC_XY_VEL_*_ACC, MPC_Z_VEL_*_ACC).
  double vel_xy_p = 1.8;
  double vel_xy_i = 0.4;
  double vel_xy_d = 0.2;
  double vel_z_p = 4.0;
  double vel_z_i = 2.0;
  double vel_z_d = 0.0;
  double vel_integrator_max_m_s2 = 3.0;
  double vel_xy_max_m_s = 2.0;
  double vel_z_up_max_m_s = 1.0;
  double vel_z_down_max_m_s = 0.7;
  // Acceleration limits. Conventional mode tilts: tilt_max bounds it. Omni
  // mode at level attitude can only use what the allocator gives laterally:
  // omni_accel_xy_max must lie inside the envelope estimate of the vehicle.
  double tilt_max_rad = 0.7853981633974483;  // MPC_TILTMAX_AIR 45 deg
  double omni_accel_xy_max_m_s2 = 3.0;
  double accel_z_up_max_m_s2 = 4.0;
  double accel_z_down_max_m_s2 = 3.0;

  // Attitude P, 1/s (MC_ROLL_P, MC_PITCH_P, MC_YAW_P); PX4's yaw weight is
  // yaw_p / roll_p.
  double att_roll_p = 6.5;
  double att_pitch_p = 6.5;
  double att_yaw_p = 2.8;
  double rate_roll_max_rad_s = 3.839724354387525;   // 220 deg/s
  double rate_pitch_max_rad_s = 3.839724354387525;  // 220 deg/s
  double rate_yaw_max_rad_s = 3.490658503988659;    // 200 deg/s
  AxisRateGains rate_roll{0.15, 0.2, 0.003, 0.0, 0.3};
  AxisRateGains rate_pitch{0.15, 0.2, 0.003, 0.0, 0.3};
  AxisRateGains rate_yaw{0.2, 0.1, 0.0, 0.0, 0.3};
  double rate_d_cutoff_hz = 30.0;  // low-pass on the measured angular acceleration

  // Flight.
  double takeoff_height_m = 1.5;
  double takeoff_speed_m_s = 0.5;
  double land_speed_m_s = 0.4;
  double land_touchdown_speed_m_s = 0.15;  // below this, and not descending: touched down
  double land_touchdown_time_s = 0.5;
  double mission_speed_max_m_s = 1.0;  // default when the mission gives none
  double mission_accel_max_m_s2 = 1.0;

  // Failsafes; a time of 0 acts at once.
  double degraded_hold_after_s = 0.2;
  double degraded_land_after_s = 5.0;
  double fence_land_after_s = 3.0;
  double lost_descent_m_s = 0.3;
  double max_altitude_m = 3.0;  // above the take-off point
  double max_speed_m_s = 3.0;   // estimated speed beyond this is a breach
  double battery_low = 0.15;    // hal_status.battery_remaining fraction
  double hal_timeout_s = 2.0;   // data time without hal_status; 0 disables
  double offboard_timeout_s = 0.5;
};

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One run-time parameter: where it lives, its range in the units of the file.
struct ParamRef {
  const char* name;
  double* value;
  double min;
  double max;
  double scale;  // stored = file value * scale (deg -> rad)
};

inline constexpr std::size_t kParamCount = 54;
using ParamTable = std::array<ParamRef, kParamCount>;

// The table of every numeric parameter of `config` (control_mode aside),
// pointing into it.
ParamTable param_table(ControllerConfig& config);

// Sets one parameter by name after checking it is finite and in range;
// "control_mode" takes 0 (omni) or 1 (conventional). On error throws
// ConfigError naming the parameter and leaves `config` unchanged.
void set_param(ControllerConfig& config, std::string_view name, double value);

// Reads a controller file. Keys not given keep their defaults; unknown keys,
// wrong types and out-of-range values throw ConfigError naming the file and
// the key.
ControllerConfig load_controller_config(const std::filesystem::path& path);
ControllerConfig parse_controller_config(const std::string& yaml_text, const std::string& origin);

}  // namespace omni::controller

#endif
