#include "omni/hal_sim/sensors/imu_model.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "sample_stats.hpp"

namespace omni::hal_sim {
namespace {

constexpr double kG = 9.80665;

ImuConfig noiseless() {
  ImuConfig config;
  config.gyro.noise_density_rad_s_sqrt_hz = 0.0;
  config.gyro.bias_walk_rad_s2_sqrt_hz = 0.0;
  config.accel.noise_density_m_s2_sqrt_hz = 0.0;
  config.accel.bias_walk_m_s3_sqrt_hz = 0.0;
  return config;
}

ImuConfig white_noise_only(double rate_hz) {
  ImuConfig config;
  config.rate_hz = rate_hz;
  config.gyro.bias_walk_rad_s2_sqrt_hz = 0.0;
  config.accel.bias_walk_m_s3_sqrt_hz = 0.0;
  return config;
}

// Runs the model on a vehicle at rest and level, stepped at its own rate, for n samples.
std::vector<ImuSample> run_at_rest(ImuModel& imu, std::size_t n) {
  std::vector<ImuSample> out;
  out.reserve(n);
  TruthSample truth;
  ImuSample sample;
  for (std::size_t k = 0; k < n; ++k) {
    truth.t_s = static_cast<double>(k) / imu.config().rate_hz;
    if (imu.sample(truth, sample)) out.push_back(sample);
  }
  return out;
}

void expect_white_noise_sigma(double rate_hz) {
  ImuModel imu(white_noise_only(rate_hz));
  constexpr std::size_t kSamples = 100'000;
  const std::vector<ImuSample> samples = run_at_rest(imu, kSamples);
  ASSERT_EQ(samples.size(), kSamples);
  const double gyro_sigma = imu.config().gyro.noise_density_rad_s_sqrt_hz * std::sqrt(rate_hz);
  const double accel_sigma = imu.config().accel.noise_density_m_s2_sqrt_hz * std::sqrt(rate_hz);
  for (int axis = 0; axis < 3; ++axis) {
    test::SampleStats gyro;
    test::SampleStats accel;
    for (const ImuSample& s : samples) {
      gyro.add(s.gyro_frd_rad_s[axis]);
      accel.add(s.accel_frd_m_s2[axis]);
    }
    std::printf("%g Hz axis %d: gyro sigma %.6f (expect %.6f), accel sigma %.5f (expect %.5f)\n",
                rate_hz, axis, gyro.stddev(), gyro_sigma, accel.stddev(), accel_sigma);
    EXPECT_NEAR(gyro.stddev(), gyro_sigma, test::stddev_tolerance(gyro_sigma, kSamples));
    EXPECT_NEAR(accel.stddev(), accel_sigma, test::stddev_tolerance(accel_sigma, kSamples));
    EXPECT_NEAR(gyro.mean(), 0.0, test::mean_tolerance(gyro_sigma, kSamples));
    const double accel_truth = axis == 2 ? -kG : 0.0;
    EXPECT_NEAR(accel.mean(), accel_truth, test::mean_tolerance(accel_sigma, kSamples));
  }
}

TEST(ImuModel, DefaultsAreTheDesignTable) {
  const ImuConfig config;
  EXPECT_EQ(config.rate_hz, 1000.0);
  EXPECT_EQ(config.gyro.noise_density_rad_s_sqrt_hz, 3.4e-4);
  EXPECT_EQ(config.gyro.bias_walk_rad_s2_sqrt_hz, 3.9e-5);
  EXPECT_EQ(config.accel.noise_density_m_s2_sqrt_hz, 4e-3);
  EXPECT_EQ(config.accel.bias_walk_m_s3_sqrt_hz, 6e-3);
  EXPECT_EQ(validate(config), "");
}

TEST(ImuModel, WhiteNoiseSigmaIsDensityTimesRootRateAt1kHz) {
  expect_white_noise_sigma(1000.0);
}

TEST(ImuModel, WhiteNoiseSigmaIsDensityTimesRootRateAt250Hz) {
  expect_white_noise_sigma(250.0);
}

// Var(bias(t) - bias(0)) = walk^2 t: checked at three times across many independent models,
// so the growth is shown to be linear, not just right at one point.
TEST(ImuModel, BiasRandomWalkVarianceGrowsLinearlyInTime) {
  constexpr int kModels = 1000;
  constexpr std::size_t kSamples = 1001;  // t = 0 .. 1 s at 1 kHz
  const std::array<std::size_t, 3> checkpoints = {250, 500, 1000};
  const Eigen::Vector3d gyro_bias0(0.01, -0.02, 0.03);
  const Eigen::Vector3d accel_bias0(0.1, 0.2, -0.3);
  std::array<test::SampleStats, 3> gyro;
  std::array<test::SampleStats, 3> accel;

  TruthSample truth;
  ImuSample sample;
  for (int m = 0; m < kModels; ++m) {
    ImuConfig config;
    config.gyro.noise_density_rad_s_sqrt_hz = 0.0;
    config.accel.noise_density_m_s2_sqrt_hz = 0.0;
    config.gyro.initial_bias_frd_rad_s = gyro_bias0;
    config.accel.initial_bias_frd_m_s2 = accel_bias0;
    config.seed = 1000 + static_cast<std::uint64_t>(m);
    ImuModel imu(config);
    std::size_t next = 0;
    for (std::size_t k = 0; k < kSamples; ++k) {
      truth.t_s = static_cast<double>(k) * 1e-3;
      ASSERT_TRUE(imu.sample(truth, sample));
      if (k == 0) {
        ASSERT_EQ(sample.gyro_frd_rad_s, gyro_bias0) << "the first sample reads the initial bias";
      }
      if (next < checkpoints.size() && k == checkpoints[next]) {
        for (int axis = 0; axis < 3; ++axis) {
          gyro[next].add(imu.gyro_bias_frd_rad_s()[axis] - gyro_bias0[axis]);
          accel[next].add(imu.accel_bias_frd_m_s2()[axis] - accel_bias0[axis]);
        }
        ++next;
      }
    }
    // With the white noise off, the output is truth + bias.
    ASSERT_EQ(sample.gyro_frd_rad_s, imu.gyro_bias_frd_rad_s());
  }
  const ImuConfig defaults;
  for (std::size_t i = 0; i < checkpoints.size(); ++i) {
    const double t_s = static_cast<double>(checkpoints[i]) * 1e-3;
    const double gyro_var = std::pow(defaults.gyro.bias_walk_rad_s2_sqrt_hz, 2) * t_s;
    const double accel_var = std::pow(defaults.accel.bias_walk_m_s3_sqrt_hz, 2) * t_s;
    const std::size_t n = gyro[i].count();
    std::printf(
        "t %.2f s: gyro bias var %.4g (expect %.4g), accel bias var %.4g (expect %.4g), "
        "n %zu\n",
        t_s, gyro[i].variance(), gyro_var, accel[i].variance(), accel_var, n);
    EXPECT_NEAR(gyro[i].variance(), gyro_var, test::variance_tolerance(gyro_var, n));
    EXPECT_NEAR(accel[i].variance(), accel_var, test::variance_tolerance(accel_var, n));
    EXPECT_NEAR(gyro[i].mean(), 0.0, test::mean_tolerance(std::sqrt(gyro_var), n));
    EXPECT_NEAR(accel[i].mean(), 0.0, test::mean_tolerance(std::sqrt(accel_var), n));
  }
}

TEST(ImuModel, AccelerometerAtRestLevelReadsMinusGAlongBodyZ) {
  ImuModel imu(noiseless());
  TruthSample truth;
  truth.angular_velocity_frd_rad_s = Eigen::Vector3d(0.1, -0.2, 0.3);
  ImuSample sample;
  ASSERT_TRUE(imu.sample(truth, sample));
  EXPECT_NEAR((sample.accel_frd_m_s2 - Eigen::Vector3d(0, 0, -kG)).norm(), 0.0, 1e-12);
  EXPECT_EQ(sample.gyro_frd_rad_s, truth.angular_velocity_frd_rad_s);
  EXPECT_EQ(sample.stamp_s, 0.0);
  EXPECT_EQ(sample.seq, 1u);
}

TEST(ImuModel, SpecificForceRotatesIntoTheBodyFrame) {
  struct Case {
    const char* name;
    Eigen::Quaterniond attitude;
    Eigen::Vector3d acceleration_ned_m_s2;
    Eigen::Vector3d expected_frd_m_s2;
  };
  const double half_pi = std::numbers::pi / 2;
  const std::vector<Case> cases = {
      // Nose up 90 deg: body x points up, along the specific force.
      {"pitch +90", Eigen::Quaterniond(Eigen::AngleAxisd(half_pi, Eigen::Vector3d::UnitY())),
       Eigen::Vector3d::Zero(), Eigen::Vector3d(kG, 0, 0)},
      // Right wing down 90 deg: body y points down, against it.
      {"roll +90", Eigen::Quaterniond(Eigen::AngleAxisd(half_pi, Eigen::Vector3d::UnitX())),
       Eigen::Vector3d::Zero(), Eigen::Vector3d(0, -kG, 0)},
      // Facing east and accelerating north at 1 m/s^2: north is to the body's left (-y).
      {"yaw +90, accelerating north",
       Eigen::Quaterniond(Eigen::AngleAxisd(half_pi, Eigen::Vector3d::UnitZ())),
       Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, -kG)},
      // Free fall reads nothing, whatever the attitude.
      {"free fall",
       Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())),
       Eigen::Vector3d(0, 0, kG), Eigen::Vector3d::Zero()},
  };
  for (const Case& c : cases) {
    ImuModel imu(noiseless());
    TruthSample truth;
    truth.attitude = c.attitude;
    truth.acceleration_ned_m_s2 = c.acceleration_ned_m_s2;
    ImuSample sample;
    ASSERT_TRUE(imu.sample(truth, sample));
    EXPECT_NEAR((sample.accel_frd_m_s2 - c.expected_frd_m_s2).norm(), 0.0, 1e-12)
        << c.name << ": got " << sample.accel_frd_m_s2.transpose();
  }
}

TEST(ImuModel, SamplesOnItsOwnRateWhateverThePhysicsStep) {
  struct Case {
    double rate_hz;
    double step_s;
    std::size_t expected_per_s;
    std::uint64_t seq_stride;
  };
  for (const Case c :
       {Case{1000.0, 0.0005, 1000, 1}, Case{250.0, 0.001, 250, 1}, Case{1000.0, 0.002, 500, 2}}) {
    ImuConfig config;
    config.rate_hz = c.rate_hz;
    ImuModel imu(config);
    TruthSample truth;
    ImuSample sample;
    std::size_t count = 0;
    std::uint64_t last_seq = 0;
    const auto steps = static_cast<int>(std::lround(1.0 / c.step_s));
    for (int k = 0; k < steps; ++k) {
      truth.t_s = k * c.step_s;
      if (!imu.sample(truth, sample)) continue;
      if (count > 0) {
        ASSERT_EQ(sample.seq - last_seq, c.seq_stride);
      }
      last_seq = sample.seq;
      ++count;
    }
    EXPECT_EQ(count, c.expected_per_s) << c.rate_hz << " Hz on " << c.step_s << " s steps";
  }
}

bool same(const ImuSample& a, const ImuSample& b) {
  return a.stamp_s == b.stamp_s && a.seq == b.seq && a.gyro_frd_rad_s == b.gyro_frd_rad_s &&
         a.accel_frd_m_s2 == b.accel_frd_m_s2;
}

TEST(ImuModel, SameSeedReplaysBitForBitAndAnotherSeedDoesNot) {
  ImuConfig config;
  config.seed = 77;
  ImuModel a(config);
  ImuModel b(config);
  config.seed = 78;
  ImuModel c(config);
  const auto sa = run_at_rest(a, 2000);
  const auto sb = run_at_rest(b, 2000);
  const auto sc = run_at_rest(c, 2000);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < sa.size(); ++i) {
    ASSERT_TRUE(same(sa[i], sb[i])) << "sample " << i;
    if (sa[i].gyro_frd_rad_s != sc[i].gyro_frd_rad_s) ++differing;
  }
  EXPECT_EQ(differing, sa.size());
}

TEST(ImuModel, SwitchingTheAccelerometerNoiseOffLeavesTheGyroNumbersAlone) {
  ImuConfig with_accel;
  with_accel.seed = 5;
  ImuConfig without_accel = with_accel;
  without_accel.accel.noise_density_m_s2_sqrt_hz = 0.0;
  without_accel.accel.bias_walk_m_s3_sqrt_hz = 0.0;
  ImuModel a(with_accel);
  ImuModel b(without_accel);
  const auto sa = run_at_rest(a, 2000);
  const auto sb = run_at_rest(b, 2000);
  for (std::size_t i = 0; i < sa.size(); ++i) {
    ASSERT_EQ(sa[i].gyro_frd_rad_s, sb[i].gyro_frd_rad_s) << "sample " << i;
  }
  EXPECT_EQ(sb.back().accel_frd_m_s2, Eigen::Vector3d(0, 0, -kG));
}

}  // namespace
}  // namespace omni::hal_sim
