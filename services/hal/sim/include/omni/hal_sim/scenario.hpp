#ifndef OMNI_HAL_SIM_SCENARIO_HPP
#define OMNI_HAL_SIM_SCENARIO_HPP

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omni/hal_sim/sensors/imu_config.hpp"
#include "omni/hal_sim/sensors/mocap_config.hpp"
#include "omni/model/simulator_core.hpp"

namespace omni::hal_sim {

// Gusts: a first-order Gauss-Markov force per NED axis (the usual coloured-noise gust model),
// with this steady-state standard deviation and correlation time.
struct GustConfig {
  double sigma_n = 0.0;
  double time_constant_s = 1.0;
};

// A force (world) and torque (body) applied for [t_s, t_s + duration_s) of sim time.
struct DisturbancePulse {
  double t_s = 0.0;
  double duration_s = 0.0;
  Eigen::Vector3d force_ned_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_frd_nm = Eigen::Vector3d::Zero();
};

struct InitialState {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();  // z < 0 starts airborne, hovering
  double yaw_rad = 0.0;
};

// Everything about a simulated flight that is not the vehicle: physics switches, where it
// starts, the air around it and its sensors. The defaults are a calm room with DESIGN.md §6's
// sensors; a scenario file overrides any part of it.
struct Scenario {
  model::SimulatorOptions physics;
  InitialState initial;
  Eigen::Vector3d wind_force_ned_n = Eigen::Vector3d::Zero();
  GustConfig gusts;
  std::vector<DisturbancePulse> pulses;
  ImuConfig imu;
  MocapConfig mocap;
};

// Reads a scenario YAML file; throws model::VehicleFileError ("<file>: <field>: <reason>").
// Keys: physics {dt_s, com_offset, tilt_thrust_loss, lateral_drag_torque}, initial
// {position_ned_m, yaw_deg}, wind {force_ned_n}, gusts {sigma_n, time_constant_s}, pulses
// [{t_s, duration_s, force_ned_n, torque_frd_nm}], imu {rate_hz, gyro_noise_density,
// gyro_bias_walk, accel_noise_density, accel_bias_walk}, mocap {rate_hz, latency_s,
// position_sigma_m, attitude_sigma_deg, dropout_probability, dropout_gap_frames [min, max],
// dropouts [{t0_s, t1_s}], dropout_mode not_delivered|invalid, outlier_probability,
// outlier_position_m, outlier_attitude_deg}. Every key is optional.
Scenario load_scenario_file(const std::string& path);
Scenario parse_scenario(const std::string& yaml_text, const std::string& origin);

// One run seed for every random process of the scenario (each draws its own streams from it).
void apply_seed(Scenario& scenario, std::uint64_t seed);

}  // namespace omni::hal_sim

#endif
