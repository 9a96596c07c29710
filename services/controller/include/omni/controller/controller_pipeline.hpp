#ifndef OMNI_CONTROLLER_CONTROLLER_PIPELINE_HPP
#define OMNI_CONTROLLER_CONTROLLER_PIPELINE_HPP

#include <cstdint>

#include "omni/msg/command.hpp"
#include "omni/msg/vehicle_state.hpp"
#include "omni/msg/wrench_setpoint.hpp"

namespace omni::controller {

// The controller's place in the pipeline before its control laws exist: one
// zero, DISARMED wrench per vehicle_state (DESIGN.md §5 rule 1), and every
// flight command refused, because nothing here can fly yet.
class ControllerPipeline {
 public:
  msg::WrenchSetpoint on_state(const msg::VehicleState& state);
  // The ack's result and reason for a command addressed to the controller.
  std::uint8_t judge(const msg::Command& cmd, const char*& reason) const;

 private:
  std::uint64_t seq_ = 0;
};

}  // namespace omni::controller

#endif
