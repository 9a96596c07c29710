#include "omni/estimator/error_state_ekf.hpp"

#include <Eigen/Cholesky>

#include "omni/estimator/rotation.hpp"

namespace omni::estimator {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// M <- F M for the sparse transition F = I + (δp/δv: I dt; δv/δθ: fv_theta; δv/δb_a: fv_ba;
// δθ/δθ: ftheta_theta − I; δθ/δb_g: −I dt). Rows are rewritten in an order that reads each
// block before it changes.
void apply_transition_left(Covariance& M, double dt, const Mat3& fv_theta, const Mat3& fv_ba,
                           const Mat3& ftheta_theta) {
  using namespace block;
  M.middleRows<3>(kPosition) += dt * M.middleRows<3>(kVelocity);
  M.middleRows<3>(kVelocity) +=
      fv_theta * M.middleRows<3>(kAttitude) + fv_ba * M.middleRows<3>(kAccelBias);
  M.middleRows<3>(kAttitude) = ftheta_theta * M.middleRows<3>(kAttitude);
  M.middleRows<3>(kAttitude) -= dt * M.middleRows<3>(kGyroBias);
}

Mat6 pose_noise_matrix(const PoseNoise& noise) {
  Mat6 R = Mat6::Zero();
  R.diagonal().head<3>().setConstant(noise.position_sigma_m * noise.position_sigma_m);
  R.diagonal().tail<3>().setConstant(noise.attitude_sigma_rad * noise.attitude_sigma_rad);
  return R;
}

// H P Hᵀ for H selecting δp and δθ.
Mat6 selected_block(const Covariance& P) {
  using namespace block;
  Mat6 S;
  S.topLeftCorner<3, 3>() = P.block<3, 3>(kPosition, kPosition);
  S.topRightCorner<3, 3>() = P.block<3, 3>(kPosition, kAttitude);
  S.bottomLeftCorner<3, 3>() = P.block<3, 3>(kAttitude, kPosition);
  S.bottomRightCorner<3, 3>() = P.block<3, 3>(kAttitude, kAttitude);
  return S;
}

}  // namespace

void propagate(FilterState& s, const Vec3& gyro_frd_rad_s, const Vec3& accel_frd_m_s2, double dt_s,
               const ImuNoise& noise) {
  using namespace block;
  if (!(dt_s > 0.0)) return;
  NominalState& x = s.x;
  const Vec3 omega = gyro_frd_rad_s - x.gyro_bias_frd_rad_s;
  const Vec3 accel = accel_frd_m_s2 - x.accel_bias_frd_m_s2;
  const Mat3 R = x.attitude.toRotationMatrix();
  const Vec3 accel_ned = R * accel + Vec3(0.0, 0.0, kGravityNed);

  x.position_ned_m += dt_s * x.velocity_ned_m_s + (0.5 * dt_s * dt_s) * accel_ned;
  x.velocity_ned_m_s += dt_s * accel_ned;
  const Eigen::Quaterniond dq = quat_exp(omega * dt_s);
  x.attitude = (x.attitude * dq).normalized();

  const Mat3 fv_theta = -dt_s * R * skew(accel);
  const Mat3 fv_ba = -dt_s * R;
  const Mat3 ftheta_theta = dq.toRotationMatrix().transpose();
  // F P Fᵀ = F (F P)ᵀ because P is symmetric.
  apply_transition_left(s.P, dt_s, fv_theta, fv_ba, ftheta_theta);
  s.P.transposeInPlace();
  apply_transition_left(s.P, dt_s, fv_theta, fv_ba, ftheta_theta);

  const double q_v =
      noise.accel_noise_density_m_s2_sqrt_hz * noise.accel_noise_density_m_s2_sqrt_hz;
  const double q_theta =
      noise.gyro_noise_density_rad_s_sqrt_hz * noise.gyro_noise_density_rad_s_sqrt_hz;
  const double q_bg = noise.gyro_bias_walk_rad_s2_sqrt_hz * noise.gyro_bias_walk_rad_s2_sqrt_hz;
  const double q_ba = noise.accel_bias_walk_m_s3_sqrt_hz * noise.accel_bias_walk_m_s3_sqrt_hz;
  auto d = s.P.diagonal();
  d.segment<3>(kVelocity).array() += q_v * dt_s;
  d.segment<3>(kAttitude).array() += q_theta * dt_s;
  d.segment<3>(kGyroBias).array() += q_bg * dt_s;
  d.segment<3>(kAccelBias).array() += q_ba * dt_s;
}

PoseInnovation pose_innovation(const FilterState& s, const Vec3& position_ned_m,
                               const Eigen::Quaterniond& attitude, const PoseNoise& noise) {
  PoseInnovation out;
  out.residual.head<3>() = position_ned_m - s.x.position_ned_m;
  out.residual.tail<3>() = quat_log(s.x.attitude.conjugate() * attitude);
  const Mat6 S = selected_block(s.P) + pose_noise_matrix(noise);
  out.nis = out.residual.dot(S.ldlt().solve(out.residual));
  return out;
}

void apply_pose(FilterState& s, const PoseInnovation& innovation, const PoseNoise& noise) {
  using namespace block;
  const Mat6 S = selected_block(s.P) + pose_noise_matrix(noise);
  Eigen::Matrix<double, 15, 6> PHt;
  PHt.leftCols<3>() = s.P.middleCols<3>(kPosition);
  PHt.rightCols<3>() = s.P.middleCols<3>(kAttitude);
  // K = P Hᵀ S⁻¹, through the symmetric solve S Kᵀ = H P.
  const Eigen::Matrix<double, 15, 6> K = S.ldlt().solve(PHt.transpose()).transpose();
  const Eigen::Matrix<double, 15, 1> dx = K * innovation.residual;
  s.P.noalias() -= K * PHt.transpose();
  s.P = 0.5 * (s.P + s.P.transpose()).eval();

  NominalState& x = s.x;
  x.position_ned_m += dx.segment<3>(kPosition);
  x.velocity_ned_m_s += dx.segment<3>(kVelocity);
  const Vec3 dtheta = dx.segment<3>(kAttitude);
  x.attitude = (x.attitude * quat_exp(dtheta)).normalized();
  x.gyro_bias_frd_rad_s += dx.segment<3>(kGyroBias);
  x.accel_bias_frd_m_s2 += dx.segment<3>(kAccelBias);

  // The error is reset about the new nominal attitude: P <- G P Gᵀ, G = I − ½[δθ]× on δθ.
  const Mat3 G = Mat3::Identity() - 0.5 * skew(dtheta);
  s.P.middleRows<3>(kAttitude) = G * s.P.middleRows<3>(kAttitude);
  s.P.middleCols<3>(kAttitude) = s.P.middleCols<3>(kAttitude) * G.transpose();
}

}  // namespace omni::estimator
