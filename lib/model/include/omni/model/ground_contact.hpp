#pragma once

// Ground contact as a constraint on the state, not a spring: the flat ground is z = 0 NED
// (z > 0 is below it) and the contact point is the body origin.
//
// Method, once per simulation step:
// - Resting: when the vehicle is on the ground and the free acceleration of its CoM
//   (gravity + rotors + disturbance, com_acceleration_ned_m_s2()) does not point up, the
//   ground carries it through the step instead of the integrator: z = 0, velocity and angular
//   velocity zero (static friction without limit: no sliding, no yawing), and roll and pitch
//   decay to level with yaw kept: q <- slerp(q, q_level, 1 - exp(-dt / tau_level)), with
//   tau_level = leveling_time_constant_s (0 snaps at once). This is what landing gear on a
//   flat floor does to a vehicle that lands slightly tilted.
// - Lift-off: otherwise the step is integrated freely; a step that ends above the ground
//   leaves on_ground false.
// - Touchdown: a free step that ends below the ground puts the vehicle back on z = 0 and
//   removes its downward velocity (perfectly inelastic, so there is no bounce and no
//   penetration); horizontal and angular motion stop at the next resting step. The reported
//   touchdown speed is the downward speed at the end of that step, which overstates the
//   speed at the crossing by at most |a_z| dt.
//
// Limits: a point contact at the origin, so legs, a tilted body touching with a rotor tip, or
// tipping over are not modelled; friction has no Coulomb limit, so lateral force while resting
// never slides the vehicle; the lift-off test ignores the CoM offset's lever on the
// acceleration of the origin. Good enough for takeoff, landing and resting on the pad, not
// for contact-rich manipulation.

#include "omni/model/rigid_body_state.hpp"

namespace omni::model {

struct GroundContactOptions {
  bool enabled = true;
  double leveling_time_constant_s = 0.05;
};

struct GroundContactStatus {
  bool on_ground = false;
  bool touched_down_last_step = false;
  int touchdown_count = 0;
  double last_touchdown_speed_m_s = 0.0;  // downward (NED +z) speed at the last touchdown
};

class GroundContact {
 public:
  explicit GroundContact(const GroundContactOptions& options = {});

  const GroundContactOptions& options() const { return options_; }
  const GroundContactStatus& status() const { return status_; }

  // A state starting at or below z = 0 starts on the ground (and is lifted onto it).
  void reset(RigidBodyState& state);

  // Whether the ground carries the vehicle through the coming step.
  bool holds(const Eigen::Vector3d& free_com_acceleration_ned_m_s2) const;

  // The resting step (see the header comment). Call instead of integrating.
  void hold(RigidBodyState& state, double dt_s);

  // After a freely integrated step: touchdown, or lift-off.
  void after_free_step(RigidBodyState& state);

 private:
  GroundContactOptions options_;
  GroundContactStatus status_;
};

}  // namespace omni::model
