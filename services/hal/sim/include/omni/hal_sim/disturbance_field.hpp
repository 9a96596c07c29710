#ifndef OMNI_HAL_SIM_DISTURBANCE_FIELD_HPP
#define OMNI_HAL_SIM_DISTURBANCE_FIELD_HPP

#include <cstdint>
#include <vector>

#include "omni/hal_sim/scenario.hpp"
#include "omni/hal_sim/sensors/random_stream.hpp"
#include "omni/model/rigid_body_state.hpp"

namespace omni::hal_sim {

// The external force and torque of a scenario at each physics step: the constant wind, the
// gusts and the scheduled pulses, summed. The gust is a first-order Gauss-Markov process per
// NED axis, advanced with its exact discretisation (a = exp(-dt/T), noise sigma sqrt(1 - a^2)),
// so its statistics do not depend on the step size. It starts at zero, as if the air were calm
// at take-off. Seeded: the same seed gives the same gusts.
class DisturbanceField {
 public:
  DisturbanceField(const Scenario& scenario, std::uint64_t seed);

  // The disturbance held over the step that starts at t_s and lasts dt_s. Call once per step,
  // in order.
  const model::Disturbance& step(double t_s, double dt_s);

 private:
  Eigen::Vector3d wind_force_ned_n_;
  GustConfig gusts_;
  std::vector<DisturbancePulse> pulses_;
  RandomStream gust_noise_;
  Eigen::Vector3d gust_ned_n_ = Eigen::Vector3d::Zero();
  model::Disturbance current_;
};

}  // namespace omni::hal_sim

#endif
