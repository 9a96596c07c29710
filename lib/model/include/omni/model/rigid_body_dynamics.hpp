#pragma once

// Rigid-body dynamics of the paper (§III), integrated with fixed-step classical RK4.
//
// Method: Newton-Euler about the centre of mass c (com_offset_frd_m, from the body origin):
//     a_c     = g + (R f_P - R A_T R^T v_c + f_D) / m
//     omega'  = J^-1 (-omega x J omega + tau_c - A_R omega + tau_D),  tau_c = tau_P - c x f_P
// with f_P, tau_P the rotor wrench in the body frame about the body origin, held constant over
// the step. The state is the body origin's, so p_o = p_c - R c gives
//     v_c = v_o + R (omega x c),   a_o = a_c - R (omega' x c + omega x (omega x c)).
// With c = 0 this is the paper's model exactly. The attitude integrates q' = q (x) (0, omega) / 2
// as a 4-vector inside RK4 (stages rotate with the normalised q) and is renormalised after
// each step.
//
// Limits and choices:
// - The paper writes -A_T v with v its body-frame velocity; here A_T acts in body axes on the
//   body-frame CoM velocity and the drag is rotated to the world: -R A_T R^T v_c. For the
//   diagonal, x/y-symmetric A_T of our files this equals a world-frame A_T until the body
//   rolls or pitches (yaw alone leaves it unchanged).
// - Constant mass and inertia; no ground effect, no wind model (use f_D), no gyroscopic
//   torque of the spinning propellers; flat, non-rotating earth with constant gravity.
// - RK4 is not symplectic: energy and angular momentum drift at O(dt^4) per unit time.
// Allocates nothing.

#include <Eigen/Core>

#include "omni/model/physical_constants.hpp"
#include "omni/model/rigid_body_state.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/model/wrench.hpp"

namespace omni::model {

struct RigidBodyParams {
  double mass_kg = 1.0;
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Identity();   // about the CoM, body axes
  Eigen::Vector3d com_offset_frd_m = Eigen::Vector3d::Zero();    // CoM - body origin
  Eigen::Matrix3d drag_translational = Eigen::Matrix3d::Zero();  // A_T, N/(m/s), body axes
  Eigen::Matrix3d drag_rotational = Eigen::Matrix3d::Zero();     // A_R, N*m/(rad/s)
  Eigen::Vector3d gravity_ned_m_s2 = Eigen::Vector3d(0.0, 0.0, kStandardGravity_m_s2);

  static RigidBodyParams from_vehicle(const VehicleSpec& vehicle);
};

struct RigidBodyAccelerations {
  Eigen::Vector3d linear_ned_m_s2 = Eigen::Vector3d::Zero();  // of the body origin
  Eigen::Vector3d angular_frd_rad_s2 = Eigen::Vector3d::Zero();
};

class RigidBodyDynamics {
 public:
  explicit RigidBodyDynamics(const RigidBodyParams& params);

  const RigidBodyParams& params() const { return params_; }

  RigidBodyAccelerations accelerations(const RigidBodyState& state, const Wrench& rotor_wrench_frd,
                                       const Disturbance& disturbance) const;

  // a_c alone: what the CoM would do if nothing but these forces acted (the ground contact
  // uses it to decide whether the vehicle lifts off).
  Eigen::Vector3d com_acceleration_ned_m_s2(const RigidBodyState& state,
                                            const Wrench& rotor_wrench_frd,
                                            const Disturbance& disturbance) const;

  // One RK4 step of dt_s > 0 with the wrench and disturbance held constant.
  void step(RigidBodyState& state, const Wrench& rotor_wrench_frd, const Disturbance& disturbance,
            double dt_s) const;

  // World-frame angular momentum about the CoM, R J omega; constant when torque-free.
  Eigen::Vector3d angular_momentum_ned(const RigidBodyState& state) const;
  // omega^T J omega / 2.
  double rotational_energy_j(const RigidBodyState& state) const;

 private:
  struct Rates;
  Rates rates(const RigidBodyState& state, const Wrench& rotor_wrench_frd,
              const Disturbance& disturbance) const;

  RigidBodyParams params_;
  Eigen::Matrix3d inertia_inverse_;
};

}  // namespace omni::model
