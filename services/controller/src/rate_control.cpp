#include "omni/controller/rate_control.hpp"

#include <algorithm>
#include <cmath>

namespace omni::controller {

void RateControl::reset() {
  integral_.setZero();
  rate_dot_.setZero();
  have_last_ = false;
}

Eigen::Vector3d RateControl::update(const ControllerConfig& c, const Eigen::Vector3d& authority_nm,
                                    const Eigen::Vector3d& rate_sp, const Eigen::Vector3d& rate,
                                    double dt_s, const Eigen::Vector3d& unallocated_torque_nm) {
  if (have_last_ && dt_s > 0.0) {
    const double alpha = 1.0 - std::exp(-2.0 * M_PI * c.rate_d_cutoff_hz * dt_s);
    rate_dot_ += alpha * ((rate - last_rate_) / dt_s - rate_dot_);
  }
  last_rate_ = rate;
  have_last_ = true;

  const AxisRateGains* gains[3] = {&c.rate_roll, &c.rate_pitch, &c.rate_yaw};
  Eigen::Vector3d torque;
  for (int i = 0; i < 3; ++i) {
    const AxisRateGains& g = *gains[i];
    const double e = rate_sp[i] - rate[i];
    const double out = g.p * e + integral_[i] - g.d * rate_dot_[i] + g.ff * rate_sp[i];
    torque[i] = out * authority_nm[i];
    // A shortfall with the sign of the error means more of the same cannot be
    // given: hold the integrator there.
    const bool blocked = unallocated_torque_nm[i] * e > 0.0 &&
                         std::abs(unallocated_torque_nm[i]) > 1e-6 * authority_nm[i];
    if (!blocked) {
      integral_[i] = std::clamp(integral_[i] + g.i * e * dt_s, -g.integrator_max, g.integrator_max);
    }
  }
  return torque;
}

}  // namespace omni::controller
