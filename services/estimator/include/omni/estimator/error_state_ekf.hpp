#ifndef OMNI_ESTIMATOR_ERROR_STATE_EKF_HPP
#define OMNI_ESTIMATOR_ERROR_STATE_EKF_HPP

// Error-state EKF for a rigid body with a strapdown IMU and pose measurements (Solà 2017,
// local attitude error). Nominal state: position and velocity in NED, attitude body FRD -> NED,
// gyro and accelerometer biases in FRD. Error state (15): δp, δv, δθ (body frame), δb_g, δb_a.
//
// Propagation integrates the bias-corrected IMU sample held over the step (the caller passes
// the mean of the step's two end samples, which makes it second order in dt) and moves the
// covariance with the first-order transition matrix, applied by block rows so a step costs a
// few hundred multiply-adds rather than two dense 15 × 15 products. Process noise is the IMU's
// white noise and bias random walk, as continuous densities.
//
// The pose update is linear in the error state: r = [p_m − p; Log(q⁻¹ ⊗ q_m)], H selects δp
// and δθ. The normalised innovation squared is returned for gating before anything changes.
//
// Limits: no lever arm between IMU and mocap pivot, no IMU scale or misalignment states; the
// transition matrix is first order (fine at IMU rates ≥ 100 Hz).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace omni::estimator {

inline constexpr double kGravityNed = 9.80665;  // m/s², +D

struct NominalState {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_m_s = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FRD -> world NED
  Eigen::Vector3d gyro_bias_frd_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_frd_m_s2 = Eigen::Vector3d::Zero();
};

using Covariance = Eigen::Matrix<double, 15, 15>;

// Indices of the error-state blocks.
namespace block {
inline constexpr int kPosition = 0;
inline constexpr int kVelocity = 3;
inline constexpr int kAttitude = 6;
inline constexpr int kGyroBias = 9;
inline constexpr int kAccelBias = 12;
}  // namespace block

struct FilterState {
  NominalState x;
  Covariance P = Covariance::Identity();
};

// Continuous noise densities of the IMU, as its datasheet (or DESIGN.md §6) gives them.
struct ImuNoise {
  double gyro_noise_density_rad_s_sqrt_hz = 3.4e-4;
  double gyro_bias_walk_rad_s2_sqrt_hz = 3.9e-5;
  double accel_noise_density_m_s2_sqrt_hz = 4e-3;
  double accel_bias_walk_m_s3_sqrt_hz = 6e-3;
};

struct PoseNoise {
  double position_sigma_m = 0.0005;
  double attitude_sigma_rad = 0.1 * 3.14159265358979323846 / 180.0;
};

struct PoseInnovation {
  Eigen::Matrix<double, 6, 1> residual = Eigen::Matrix<double, 6, 1>::Zero();  // [δp; δθ]
  double nis = 0.0;  // rᵀ S⁻¹ r, χ²(6) when the filter is consistent
};

// Moves `s` forward by dt_s under the IMU sample (gyro, specific force, FRD).
void propagate(FilterState& s, const Eigen::Vector3d& gyro_frd_rad_s,
               const Eigen::Vector3d& accel_frd_m_s2, double dt_s, const ImuNoise& noise);

// Innovation of a pose against `s`, and its NIS; `s` is not changed.
PoseInnovation pose_innovation(const FilterState& s, const Eigen::Vector3d& position_ned_m,
                               const Eigen::Quaterniond& attitude, const PoseNoise& noise);

// Applies the pose measurement whose innovation was computed on this same `s`.
void apply_pose(FilterState& s, const PoseInnovation& innovation, const PoseNoise& noise);

}  // namespace omni::estimator

#endif  // OMNI_ESTIMATOR_ERROR_STATE_EKF_HPP
