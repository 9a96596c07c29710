#ifndef OMNI_CONTROLLER_CASCADE_HPP
#define OMNI_CONTROLLER_CASCADE_HPP

// The whole cascade for one state: reference in, body wrench out.
//
//   position P -> velocity PID -> a_sp -> F_ned = m (a_sp - g)
//   omni:          attitude setpoint from the reference's strategy (level by
//                  default); body force = R^T F_ned, all three axes.
//   conventional:  attitude = attitude_from_thrust(F_ned, yaw) (PX4); body
//                  force = (0, 0, -|F|), no lateral force.
//   attitude P -> rate PID -> torque (N m, via the torque authority).
//
// Horizontal acceleration limit: conventional and min-tilt take PX4's tilt
// limit; omni level and fixed take acceleration.omni_xy_max_m_s2, capped by
// the vehicle's level lateral envelope. Min-tilt stays level while the
// demand fits that envelope and tilts only for the excess.
// Allocation-free.

#include <cstdint>

#include "omni/controller/attitude_control.hpp"
#include "omni/controller/control_types.hpp"
#include "omni/controller/controller_config.hpp"
#include "omni/controller/position_control.hpp"
#include "omni/controller/rate_control.hpp"
#include "omni/controller/vehicle_limits.hpp"

namespace omni::controller {

struct CascadeOutput {
  BodyWrench wrench;
  Eigen::Vector3d accel_sp_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_ned_n = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude_sp = Eigen::Quaterniond::Identity();
  Eigen::Vector3d rate_sp = Eigen::Vector3d::Zero();
};

class Cascade {
 public:
  explicit Cascade(const VehicleLimits& limits) : limits_(limits) {}
  void reset();
  const CascadeOutput& update(const ControllerConfig& c, std::uint8_t control_mode,
                              const Reference& ref, const Estimate& est, double dt_s,
                              const AllocatorFeedback& feedback);
  const CascadeOutput& output() const { return out_; }
  const VehicleLimits& limits() const { return limits_; }
  const PositionControl& position() const { return position_; }
  // The horizontal acceleration omni mode may ask for at level attitude.
  double omni_accel_xy_max(const ControllerConfig& c) const;

 private:
  VehicleLimits limits_;
  PositionControl position_;
  RateControl rate_;
  CascadeOutput out_;
};

}  // namespace omni::controller

#endif
