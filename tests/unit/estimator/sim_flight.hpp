#ifndef OMNI_TESTS_UNIT_ESTIMATOR_SIM_FLIGHT_HPP
#define OMNI_TESTS_UNIT_ESTIMATOR_SIM_FLIGHT_HPP

// Simulated estimator input for the tests: a smooth, flight-like trajectory known in closed
// form (so the truth has exact acceleration and body rates), sampled by hal-sim's seeded IMU
// and mocap models at 1 ms steps, and delivered as the HAL delivers it: each step's due
// mocap_pose first (seq 1, 2, 3, ... over published frames), then the step's imu carrying the
// last mocap seq.

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omni/estimator/estimator_pipeline.hpp"
#include "omni/hal_sim/sensors/imu_config.hpp"
#include "omni/hal_sim/sensors/mocap_config.hpp"
#include "omni/hal_sim/sensors/truth_sample.hpp"

namespace omni::test {

// Position sweeps a few metres at up to ~1.6 m/s; roll and pitch swing ±15°, yaw turns
// steadily: every bias is observable, as in a real flight.
hal_sim::TruthSample flight_motion(double t_s);

struct FlightConfig {
  double duration_s = 60.0;
  double step_s = 0.001;
  hal_sim::ImuConfig imu;
  hal_sim::MocapConfig mocap;
  std::uint32_t clock_id = 7;
  FlightConfig();
};

struct FlightSample {
  double t_s = 0.0;
  hal_sim::TruthSample truth;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
  msg::VehicleState estimate;
  std::uint64_t filter_history = 0;
};

struct FlightLog {
  std::vector<FlightSample> samples;
  std::vector<msg::EstimatorStatus> statuses;
  std::uint64_t rejected_callbacks = 0;
  std::uint64_t outliers_injected = 0;
  // Filter covariance of [δp; δv; δθ] against the truth error, for NEES: one per sample.
  std::vector<double> nees;
};

// Runs the flight through `pipeline`; `nees` is filled from pipeline.filter() after each imu.
FlightLog fly(const FlightConfig& config, estimator::EstimatorPipeline& pipeline);

struct ErrorRms {
  double position_m = 0.0;
  double velocity_m_s = 0.0;
  double attitude_rad = 0.0;
};
ErrorRms rms_after(const FlightLog& log, double from_s);
double position_error_m(const FlightSample& s);
double attitude_error_rad(const FlightSample& s);

}  // namespace omni::test

#endif
