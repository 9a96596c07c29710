#ifndef OMNI_CONTROLLER_RATE_CONTROL_HPP
#define OMNI_CONTROLLER_RATE_CONTROL_HPP

// PX4's rate PID (RateControl): P and I on the rate error, D on the measured
// angular acceleration (low-passed at rate.d_cutoff_hz), feed-forward of the
// rate setpoint, integrator limited per axis. The PID's output is PX4's
// normalised torque; it is multiplied by the vehicle's per-axis torque
// authority (VehicleLimits::torque_authority_nm) to give N m. The integrator
// does not grow on an axis where the allocator reported a torque shortfall
// in the direction the error pushes.

#include <Eigen/Core>

#include "omni/controller/controller_config.hpp"

namespace omni::controller {

class RateControl {
 public:
  void reset();
  // Torque, body FRD N m.
  Eigen::Vector3d update(const ControllerConfig& c, const Eigen::Vector3d& authority_nm,
                         const Eigen::Vector3d& rate_sp, const Eigen::Vector3d& rate, double dt_s,
                         const Eigen::Vector3d& unallocated_torque_nm);

  const Eigen::Vector3d& integrator() const { return integral_; }

 private:
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_rate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_dot_ = Eigen::Vector3d::Zero();
  bool have_last_ = false;
};

}  // namespace omni::controller

#endif
