#include "omni/model/rigid_body_dynamics.hpp"

#include <stdexcept>

namespace omni::model {

struct RigidBodyDynamics::Rates {
  Eigen::Vector3d position_ned_m_s;
  Eigen::Vector3d velocity_ned_m_s2;
  Eigen::Vector4d attitude_xyzw_per_s;  // Eigen's coefficient order
  Eigen::Vector3d angular_velocity_frd_rad_s2;
};

namespace {

// The translational part shared by accelerations() and com_acceleration_ned_m_s2().
Eigen::Vector3d com_acceleration(const RigidBodyParams& p, const Eigen::Matrix3d& body_to_world,
                                 const RigidBodyState& state, const Wrench& rotor_wrench_frd,
                                 const Disturbance& disturbance) {
  const Eigen::Vector3d& omega = state.angular_velocity_frd_rad_s;
  const Eigen::Vector3d com_velocity_ned_m_s =
      state.velocity_ned_m_s + body_to_world * omega.cross(p.com_offset_frd_m);
  const Eigen::Vector3d drag_ned_n =
      -body_to_world * (p.drag_translational * (body_to_world.transpose() * com_velocity_ned_m_s));
  return p.gravity_ned_m_s2 +
         (body_to_world * rotor_wrench_frd.force_frd_n + drag_ned_n + disturbance.force_ned_n) /
             p.mass_kg;
}

RigidBodyState advanced(const RigidBodyState& state, const Eigen::Vector3d& dp,
                        const Eigen::Vector3d& dv, const Eigen::Vector4d& dq,
                        const Eigen::Vector3d& dw) {
  RigidBodyState out;
  out.position_ned_m = state.position_ned_m + dp;
  out.velocity_ned_m_s = state.velocity_ned_m_s + dv;
  out.attitude.coeffs() = state.attitude.coeffs() + dq;
  out.angular_velocity_frd_rad_s = state.angular_velocity_frd_rad_s + dw;
  return out;
}

}  // namespace

RigidBodyParams RigidBodyParams::from_vehicle(const VehicleSpec& vehicle) {
  RigidBodyParams p;
  p.mass_kg = vehicle.mass_kg;
  p.inertia_kg_m2 = vehicle.inertia_kg_m2;
  p.com_offset_frd_m = vehicle.com_offset_frd_m;
  p.drag_translational = vehicle.drag_translational;
  p.drag_rotational = vehicle.drag_rotational;
  return p;
}

RigidBodyDynamics::RigidBodyDynamics(const RigidBodyParams& params)
    : params_(params), inertia_inverse_(params.inertia_kg_m2.inverse()) {
  if (!(params.mass_kg > 0.0)) throw std::invalid_argument("RigidBodyDynamics: mass must be > 0");
  if (!inertia_inverse_.allFinite()) {
    throw std::invalid_argument("RigidBodyDynamics: inertia must be invertible");
  }
}

RigidBodyDynamics::Rates RigidBodyDynamics::rates(const RigidBodyState& state,
                                                  const Wrench& rotor_wrench_frd,
                                                  const Disturbance& disturbance) const {
  // RK4 stages carry a slightly non-unit q; forces must not scale with its norm.
  const Eigen::Matrix3d body_to_world = state.attitude.normalized().toRotationMatrix();
  const Eigen::Vector3d& omega = state.angular_velocity_frd_rad_s;
  const Eigen::Vector3d& c = params_.com_offset_frd_m;

  const Eigen::Vector3d torque_about_com_frd_nm =
      rotor_wrench_frd.torque_frd_nm - c.cross(rotor_wrench_frd.force_frd_n);
  const Eigen::Vector3d angular_acceleration =
      inertia_inverse_ * (-omega.cross(params_.inertia_kg_m2 * omega) + torque_about_com_frd_nm -
                          params_.drag_rotational * omega + disturbance.torque_frd_nm);
  const Eigen::Vector3d com_accel =
      com_acceleration(params_, body_to_world, state, rotor_wrench_frd, disturbance);

  Rates r;
  r.position_ned_m_s = state.velocity_ned_m_s;
  r.velocity_ned_m_s2 =
      com_accel - body_to_world * (angular_acceleration.cross(c) + omega.cross(omega.cross(c)));
  const Eigen::Quaterniond omega_quaternion(0.0, omega.x(), omega.y(), omega.z());
  r.attitude_xyzw_per_s = 0.5 * (state.attitude * omega_quaternion).coeffs();
  r.angular_velocity_frd_rad_s2 = angular_acceleration;
  return r;
}

RigidBodyAccelerations RigidBodyDynamics::accelerations(const RigidBodyState& state,
                                                        const Wrench& rotor_wrench_frd,
                                                        const Disturbance& disturbance) const {
  const Rates r = rates(state, rotor_wrench_frd, disturbance);
  return RigidBodyAccelerations{r.velocity_ned_m_s2, r.angular_velocity_frd_rad_s2};
}

Eigen::Vector3d RigidBodyDynamics::com_acceleration_ned_m_s2(const RigidBodyState& state,
                                                             const Wrench& rotor_wrench_frd,
                                                             const Disturbance& disturbance) const {
  return com_acceleration(params_, state.attitude.normalized().toRotationMatrix(), state,
                          rotor_wrench_frd, disturbance);
}

void RigidBodyDynamics::step(RigidBodyState& state, const Wrench& rotor_wrench_frd,
                             const Disturbance& disturbance, double dt_s) const {
  if (!(dt_s > 0.0)) throw std::invalid_argument("RigidBodyDynamics::step: dt must be > 0");
  const double h = dt_s;
  const Rates k1 = rates(state, rotor_wrench_frd, disturbance);
  const Rates k2 =
      rates(advanced(state, 0.5 * h * k1.position_ned_m_s, 0.5 * h * k1.velocity_ned_m_s2,
                     0.5 * h * k1.attitude_xyzw_per_s, 0.5 * h * k1.angular_velocity_frd_rad_s2),
            rotor_wrench_frd, disturbance);
  const Rates k3 =
      rates(advanced(state, 0.5 * h * k2.position_ned_m_s, 0.5 * h * k2.velocity_ned_m_s2,
                     0.5 * h * k2.attitude_xyzw_per_s, 0.5 * h * k2.angular_velocity_frd_rad_s2),
            rotor_wrench_frd, disturbance);
  const Rates k4 = rates(advanced(state, h * k3.position_ned_m_s, h * k3.velocity_ned_m_s2,
                                  h * k3.attitude_xyzw_per_s, h * k3.angular_velocity_frd_rad_s2),
                         rotor_wrench_frd, disturbance);
  const double w = h / 6.0;
  state = advanced(state,
                   w * (k1.position_ned_m_s + 2.0 * k2.position_ned_m_s +
                        2.0 * k3.position_ned_m_s + k4.position_ned_m_s),
                   w * (k1.velocity_ned_m_s2 + 2.0 * k2.velocity_ned_m_s2 +
                        2.0 * k3.velocity_ned_m_s2 + k4.velocity_ned_m_s2),
                   w * (k1.attitude_xyzw_per_s + 2.0 * k2.attitude_xyzw_per_s +
                        2.0 * k3.attitude_xyzw_per_s + k4.attitude_xyzw_per_s),
                   w * (k1.angular_velocity_frd_rad_s2 + 2.0 * k2.angular_velocity_frd_rad_s2 +
                        2.0 * k3.angular_velocity_frd_rad_s2 + k4.angular_velocity_frd_rad_s2));
  state.attitude.normalize();
}

Eigen::Vector3d RigidBodyDynamics::angular_momentum_ned(const RigidBodyState& state) const {
  return state.attitude.normalized().toRotationMatrix() *
         (params_.inertia_kg_m2 * state.angular_velocity_frd_rad_s);
}

double RigidBodyDynamics::rotational_energy_j(const RigidBodyState& state) const {
  const Eigen::Vector3d& omega = state.angular_velocity_frd_rad_s;
  return 0.5 * omega.dot(params_.inertia_kg_m2 * omega);
}

}  // namespace omni::model
