// The estimator's YAML settings: the shipped file is the defaults, and a bad file is refused
// naming the field.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "omni/estimator/estimator_config_file.hpp"

namespace omni::estimator {
namespace {

std::string write_temp(const std::string& text) {
  const std::string path = ::testing::TempDir() + "estimator_config_" +
                           std::to_string(std::hash<std::string>{}(text)) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& text) {
  try {
    load_estimator_config(write_temp(text));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(EstimatorConfigFile, TheShippedFileHoldsTheDefaults) {
  const PipelineConfig c =
      load_estimator_config(std::string(OMNI_SOURCE_DIR) + "/deploy/estimator.yaml");
  const PipelineConfig d;
  EXPECT_DOUBLE_EQ(c.filter.imu.gyro_noise_density_rad_s_sqrt_hz,
                   d.filter.imu.gyro_noise_density_rad_s_sqrt_hz);
  EXPECT_DOUBLE_EQ(c.filter.imu.accel_bias_walk_m_s3_sqrt_hz,
                   d.filter.imu.accel_bias_walk_m_s3_sqrt_hz);
  EXPECT_NEAR(c.filter.mocap.attitude_sigma_rad, d.filter.mocap.attitude_sigma_rad, 1e-15);
  EXPECT_NEAR(c.filter.initial.attitude_rad, d.filter.initial.attitude_rad, 1e-4);
  EXPECT_EQ(c.filter.history_length, d.filter.history_length);
  EXPECT_EQ(c.filter.reset_after_rejections, d.filter.reset_after_rejections);
  EXPECT_DOUBLE_EQ(c.filter.lost_after_s, d.filter.lost_after_s);
  EXPECT_DOUBLE_EQ(c.limits.max_accel_m_s2, d.limits.max_accel_m_s2);
  EXPECT_EQ(c.status_period_ns, d.status_period_ns);
  EXPECT_EQ(c.max_pose_lead_ns, d.max_pose_lead_ns);
}

TEST(EstimatorConfigFile, ValuesAreReadAndBadOnesNameTheField) {
  const PipelineConfig c = load_estimator_config(
      write_temp("filter:\n  lost_after_s: 2.5\n  history_length: 64\nstatus:\n  rate_hz: 20\n"));
  EXPECT_DOUBLE_EQ(c.filter.lost_after_s, 2.5);
  EXPECT_EQ(c.filter.history_length, 64u);
  EXPECT_EQ(c.status_period_ns, 50'000'000u);

  EXPECT_NE(error_of("").find("is empty (no settings): write {} to take every default"),
            std::string::npos)
      << error_of("");
  EXPECT_EQ(error_of("{}"), "");
  EXPECT_NE(error_of("filter:\n  gate_nis: -3\n").find("filter.gate_nis"), std::string::npos);
  EXPECT_NE(error_of("filter:\n  gate_nsi: 3\n").find("filter.gate_nsi: unknown"),
            std::string::npos);
  EXPECT_NE(error_of("imu:\n  gyro_noise_density_rad_s_sqrt_hz: lots\n")
                .find("imu.gyro_noise_density_rad_s_sqrt_hz"),
            std::string::npos);
  EXPECT_NE(error_of("filters:\n  gate_nis: 3\n").find("filters: unknown section"),
            std::string::npos);
  EXPECT_NE(error_of("filter:\n  history_length: -4\n").find("filter.history_length"),
            std::string::npos);
  EXPECT_NE(error_of("limits:\n  max_gyro_rad_s: 0\n").find("limits.max_gyro_rad_s"),
            std::string::npos);
  // A tolerance of 1 would take a zero quaternion (a driver's "not tracked") as a pose.
  EXPECT_NE(error_of("limits:\n  quaternion_norm_tolerance: 1\n")
                .find("limits.quaternion_norm_tolerance: must be < 0.5"),
            std::string::npos);
  EXPECT_NE(error_of("filter: [1, 2\n").find(".yaml"), std::string::npos);
}

// An error names the setting as the file spells it, not as it is kept (radians, other
// sections), and no number wraps or overflows on its way in.
TEST(EstimatorConfigFile, ErrorsNameTheFilesOwnKeyAndNothingWraps) {
  const std::string sigma = error_of("mocap:\n  attitude_sigma_deg: 0\n");
  EXPECT_NE(sigma.find("mocap.attitude_sigma_deg: must be finite"), std::string::npos) << sigma;
  const std::string agree = error_of("filter:\n  init_agreement_deg: .nan\n");
  EXPECT_NE(agree.find("filter.init_agreement_deg"), std::string::npos) << agree;
  const std::string wraps = error_of("filter:\n  init_poses: 4294967297\n");
  EXPECT_NE(wraps.find("filter.init_poses: too large"), std::string::npos) << wraps;
  const std::string slow = error_of("status:\n  rate_hz: 1e-15\n");
  EXPECT_NE(slow.find("status.rate_hz"), std::string::npos) << slow;
  const std::string twice = error_of("filter:\n  gate_nis: 3\n  gate_nis: 4\n");
  EXPECT_NE(twice.find("filter.gate_nis: duplicate key"), std::string::npos) << twice;
  const std::string sections = error_of("filter:\n  gate_nis: 3\nfilter:\n  gate_nis: 4\n");
  EXPECT_NE(sections.find("filter: duplicate section"), std::string::npos) << sections;
  const std::string lead = error_of("status:\n  max_pose_lead_s: 1e300\n");
  EXPECT_NE(lead.find("status.max_pose_lead_s"), std::string::npos) << lead;
}

// YAML says a quoted "2.5" is text; a file that quotes a number has most likely put a string
// where it meant something else, and is told so rather than read.
TEST(EstimatorConfigFile, AQuotedNumberIsRefusedAsText) {
  const std::string real = error_of("filter:\n  lost_after_s: \"2.5\"\n");
  EXPECT_NE(real.find("filter.lost_after_s: must be a number, got the string \"2.5\""),
            std::string::npos)
      << real;
  const std::string whole = error_of("filter:\n  history_length: '64'\n");
  EXPECT_NE(whole.find("filter.history_length: must be a whole number, got the string \"64\""),
            std::string::npos)
      << whole;
  const std::string rate = error_of("status:\n  rate_hz: \"20\"\n");
  EXPECT_NE(rate.find("status.rate_hz: must be a number"), std::string::npos) << rate;
}

}  // namespace
}  // namespace omni::estimator
