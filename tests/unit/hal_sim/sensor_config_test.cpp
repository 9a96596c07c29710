#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "omni/hal_sim/sensors/imu_config.hpp"
#include "omni/hal_sim/sensors/imu_model.hpp"
#include "omni/hal_sim/sensors/mocap_config.hpp"
#include "omni/hal_sim/sensors/mocap_model.hpp"

namespace omni::hal_sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <typename Config>
struct BadValue {
  const char* field;  // the message must start with this
  std::function<void(Config&)> spoil;
};

template <typename Config>
void expect_each_names_its_field(const std::vector<BadValue<Config>>& cases) {
  for (const BadValue<Config>& c : cases) {
    Config config;
    c.spoil(config);
    const std::string error = validate(config);
    EXPECT_EQ(error.rfind(c.field, 0), 0u)
        << "expected the message to start with " << c.field << ", got: " << error;
    EXPECT_NE(error.find(':'), std::string::npos) << error;
  }
}

TEST(SensorConfig, ImuErrorsNameTheField) {
  using C = ImuConfig;
  expect_each_names_its_field<C>({
      {"rate_hz", [](C& c) { c.rate_hz = 0.0; }},
      {"rate_hz", [](C& c) { c.rate_hz = -100.0; }},
      {"rate_hz", [](C& c) { c.rate_hz = kNaN; }},
      {"gyro.noise_density_rad_s_sqrt_hz", [](C& c) { c.gyro.noise_density_rad_s_sqrt_hz = -1; }},
      {"gyro.bias_walk_rad_s2_sqrt_hz", [](C& c) { c.gyro.bias_walk_rad_s2_sqrt_hz = kInf; }},
      {"gyro.initial_bias_frd_rad_s", [](C& c) { c.gyro.initial_bias_frd_rad_s.y() = kNaN; }},
      {"accel.noise_density_m_s2_sqrt_hz",
       [](C& c) { c.accel.noise_density_m_s2_sqrt_hz = -1e-3; }},
      {"accel.bias_walk_m_s3_sqrt_hz", [](C& c) { c.accel.bias_walk_m_s3_sqrt_hz = kNaN; }},
      {"accel.initial_bias_frd_m_s2", [](C& c) { c.accel.initial_bias_frd_m_s2.z() = -kInf; }},
  });
}

TEST(SensorConfig, MocapErrorsNameTheField) {
  using C = MocapConfig;
  expect_each_names_its_field<C>({
      {"rate_hz", [](C& c) { c.rate_hz = 0.0; }},
      {"latency_s", [](C& c) { c.latency_s = -0.001; }},
      {"latency_s", [](C& c) { c.latency_s = 1.0; }},  // 120 frames in flight
      {"position_sigma_m", [](C& c) { c.position_sigma_m = -1e-4; }},
      {"attitude_sigma_rad", [](C& c) { c.attitude_sigma_rad = kNaN; }},
      {"mean_error_m", [](C& c) { c.mean_error_m = -1.0; }},
      {"mean_error_m", [](C& c) { c.mean_error_m = 1.5; }},  // every pose would be refused
      {"dropout_probability", [](C& c) { c.dropout_probability = 1.5; }},
      {"dropout_probability", [](C& c) { c.dropout_probability = kNaN; }},
      {"dropout_gap_min_frames", [](C& c) { c.dropout_gap_min_frames = 0; }},
      {"dropout_gap_max_frames",
       [](C& c) {
         c.dropout_gap_min_frames = 5;
         c.dropout_gap_max_frames = 4;
       }},
      {"scheduled_dropouts[1]",
       [](C& c) {
         c.scheduled_dropouts = {{1.0, 2.0}, {3.0, 3.0}};
       }},
      {"scheduled_dropouts[0]",
       [](C& c) {
         c.scheduled_dropouts = {{4.0, 2.0}};
       }},
      {"scheduled_dropouts[0]",
       [](C& c) {
         c.scheduled_dropouts = {{0.0, kInf}};
       }},
      {"outlier_probability", [](C& c) { c.outlier_probability = -0.1; }},
      {"outlier_position_m", [](C& c) { c.outlier_position_m = -0.05; }},
      {"outlier_attitude_rad", [](C& c) { c.outlier_attitude_rad = 4.0; }},
  });
}

TEST(SensorConfig, EdgeValuesAreAccepted) {
  MocapConfig mocap;
  mocap.latency_s = 0.0;
  mocap.position_sigma_m = 0.0;
  mocap.dropout_probability = 1.0;
  mocap.outlier_probability = 1.0;
  mocap.scheduled_dropouts = {{0.0, 1e-6}};
  mocap.mean_error_m = 1.0;
  EXPECT_EQ(validate(mocap), "");
  ImuConfig imu;
  imu.gyro.noise_density_rad_s_sqrt_hz = 0.0;
  imu.accel.bias_walk_m_s3_sqrt_hz = 0.0;
  EXPECT_EQ(validate(imu), "");
}

TEST(SensorConfig, ModelsRefuseABadConfigWithTheSameMessage) {
  ImuConfig imu;
  imu.rate_hz = 0.0;
  try {
    ImuModel model(imu);
    FAIL() << "ImuModel accepted rate_hz 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), validate(imu));
  }
  MocapConfig mocap;
  mocap.scheduled_dropouts = {{2.0, 1.0}};
  try {
    MocapModel model(mocap);
    FAIL() << "MocapModel accepted an empty window";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), validate(mocap));
    std::printf("message: %s\n", e.what());
  }
}

}  // namespace
}  // namespace omni::hal_sim
