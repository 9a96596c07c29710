#include "omni/model/thrust_attitude.hpp"

#include <cmath>

namespace omni::model {

Eigen::Quaterniond attitude_from_thrust(const Eigen::Vector3d& thrust_ned, double yaw_rad) {
  Eigen::Vector3d body_z = -thrust_ned;
  if (body_z.squaredNorm() < 1e-12) body_z = Eigen::Vector3d::UnitZ();
  body_z.normalize();
  const Eigen::Vector3d y_c(-std::sin(yaw_rad), std::cos(yaw_rad), 0.0);
  Eigen::Vector3d body_x = y_c.cross(body_z);
  if (body_z.z() < 0.0) body_x = -body_x;
  if (body_x.squaredNorm() < 1e-12) body_x = Eigen::Vector3d::UnitX();
  body_x.normalize();
  Eigen::Matrix3d r;
  r.col(0) = body_x;
  r.col(1) = body_z.cross(body_x);
  r.col(2) = body_z;
  return Eigen::Quaterniond(r).normalized();
}

double yaw_of(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

}  // namespace omni::model
