#ifndef OMNI_ESTIMATOR_ROTATION_HPP
#define OMNI_ESTIMATOR_ROTATION_HPP

// The SO(3) maps the error-state filter is written in: a body-frame rotation vector δθ perturbs
// an attitude on the right, q_true = q ⊗ Exp(δθ) (Solà, "Quaternion kinematics for the
// error-state Kalman filter", local perturbations).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace omni::estimator {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

inline Eigen::Quaterniond quat_exp(const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle < 1e-9) {
    // Second-order series: exact to double precision at these angles and free of 0/0.
    Eigen::Quaterniond q(1.0, 0.5 * rotation_vector.x(), 0.5 * rotation_vector.y(),
                         0.5 * rotation_vector.z());
    return q.normalized();
  }
  const double s = std::sin(0.5 * angle) / angle;
  return Eigen::Quaterniond(std::cos(0.5 * angle), s * rotation_vector.x(), s * rotation_vector.y(),
                            s * rotation_vector.z());
}

// The shortest rotation vector of q (|angle| <= pi): q and -q give the same one.
inline Eigen::Vector3d quat_log(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = q_in.w() < 0.0 ? Eigen::Quaterniond(-q_in.coeffs()) : q_in;
  const double n = q.vec().norm();
  if (n < 1e-12) return 2.0 * q.vec();
  return (2.0 * std::atan2(n, q.w()) / n) * q.vec();
}

}  // namespace omni::estimator

#endif  // OMNI_ESTIMATOR_ROTATION_HPP
