// The error-state EKF's propagation and pose update on cases with a known answer.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "omni/estimator/error_state_ekf.hpp"
#include "omni/estimator/rotation.hpp"

namespace omni::estimator {
namespace {

FilterState small_covariance() {
  FilterState s;
  s.P = Covariance::Identity() * 1e-6;
  return s;
}

TEST(ErrorStateEkf, LevelAtRestStaysPutWhileTheVelocityVarianceGrowsByTheNoiseDensity) {
  FilterState s = small_covariance();
  const ImuNoise noise;
  const Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  const Eigen::Vector3d accel(0.0, 0.0, -kGravityNed);
  for (int k = 0; k < 1000; ++k) propagate(s, gyro, accel, 0.001, noise);
  EXPECT_LT(s.x.position_ned_m.norm(), 1e-12);
  EXPECT_LT(s.x.velocity_ned_m_s.norm(), 1e-12);
  EXPECT_LT(quat_log(s.x.attitude).norm(), 1e-12);
  // Horizontal velocity also gains from attitude uncertainty tilting gravity; the vertical
  // axis sees only the accelerometer: P0 + q_v t + σ_ba² t² + q_ba t³ / 3 at t = 1 s.
  const double q_v =
      noise.accel_noise_density_m_s2_sqrt_hz * noise.accel_noise_density_m_s2_sqrt_hz;
  const double q_ba = noise.accel_bias_walk_m_s3_sqrt_hz * noise.accel_bias_walk_m_s3_sqrt_hz;
  const double expected_vz = 1e-6 + q_v + 1e-6 + q_ba / 3.0;
  EXPECT_NEAR(s.P(block::kVelocity + 2, block::kVelocity + 2), expected_vz, 0.02 * expected_vz);
  EXPECT_GT(s.P(block::kVelocity, block::kVelocity),
            s.P(block::kVelocity + 2, block::kVelocity + 2));
  EXPECT_TRUE(s.P.isApprox(s.P.transpose(), 1e-12));
}

TEST(ErrorStateEkf, ConstantRateIntegratesToTheExactRotation) {
  FilterState s = small_covariance();
  const Eigen::Vector3d rate(0.3, -0.2, 1.1);
  // Specific force that keeps the body still: -g expressed in the rotating body frame; use
  // free fall instead (zero specific force) so translation is just gravity.
  for (int k = 0; k < 2000; ++k) propagate(s, rate, Eigen::Vector3d::Zero(), 0.0005, ImuNoise{});
  const Eigen::Quaterniond expected = quat_exp(rate * 1.0);
  EXPECT_LT(s.x.attitude.angularDistance(expected), 1e-9);
  EXPECT_NEAR(s.x.position_ned_m.z(), 0.5 * kGravityNed, 1e-9);
  EXPECT_NEAR(s.x.velocity_ned_m_s.z(), kGravityNed, 1e-9);
}

TEST(ErrorStateEkf, EqualPriorAndMeasurementTrustMovesHalfwayAndHalvesTheVariance) {
  FilterState s;
  s.P = Covariance::Identity() * 1e-2;
  PoseNoise noise;
  noise.position_sigma_m = 0.001;
  noise.attitude_sigma_rad = 0.002;
  s.P.block<3, 3>(block::kPosition, block::kPosition) = Eigen::Matrix3d::Identity() * 1e-6;
  s.P.block<3, 3>(block::kAttitude, block::kAttitude) = Eigen::Matrix3d::Identity() * 4e-6;
  const Eigen::Vector3d measured_p(0.002, -0.001, 0.0);
  const Eigen::Vector3d dtheta(0.0, 0.0, 0.004);
  const PoseInnovation inn = pose_innovation(s, measured_p, quat_exp(dtheta), noise);
  // r = [0.002, -0.001, 0, 0, 0, 0.004], S = 2 R: NIS = Σ r² / (2 σ²).
  const double expected_nis = (4e-6 + 1e-6) / 2e-6 + 16e-6 / 8e-6;
  EXPECT_NEAR(inn.nis, expected_nis, 1e-9);
  apply_pose(s, inn, noise);
  EXPECT_LT((s.x.position_ned_m - 0.5 * measured_p).norm(), 1e-12);
  EXPECT_LT((quat_log(s.x.attitude) - 0.5 * dtheta).norm(), 1e-9);
  EXPECT_NEAR(s.P(0, 0), 0.5e-6, 1e-12);
  EXPECT_NEAR(s.P(block::kAttitude, block::kAttitude), 2e-6, 1e-10);
}

TEST(ErrorStateEkf, QuaternionLogIsTheShortestRotationAndInvertsExp) {
  const Eigen::Vector3d v(0.4, -1.2, 2.0);
  EXPECT_LT((quat_log(quat_exp(v)) - v).norm(), 1e-12);
  Eigen::Quaterniond q = quat_exp(v);
  q.coeffs() = -q.coeffs();
  EXPECT_LT((quat_log(q) - v).norm(), 1e-12);
  EXPECT_LT(quat_log(Eigen::Quaterniond::Identity()).norm(), 1e-15);
}

}  // namespace
}  // namespace omni::estimator
