#ifndef OMNI_ALLOCATOR_ALLOCATOR_PIPELINE_HPP
#define OMNI_ALLOCATOR_ALLOCATOR_PIPELINE_HPP

#include <cstdint>

#include "omni/model/vehicle.hpp"
#include "omni/msg/actuator_command.hpp"
#include "omni/msg/allocator_status.hpp"
#include "omni/msg/wrench_setpoint.hpp"

namespace omni::allocator {

// The allocator's place in the pipeline before any allocator exists: one
// motors-safe actuator_command and one allocator_status per wrench
// (DESIGN.md §5 rule 1), sized for the vehicle file's rotors.
class AllocatorPipeline {
 public:
  explicit AllocatorPipeline(const model::VehicleSpec& vehicle);

  struct Output {
    msg::ActuatorCommand command;
    msg::AllocatorStatus status;
  };
  const Output& on_wrench(const msg::WrenchSetpoint& wrench);

 private:
  std::uint8_t rotor_count_;
  std::uint64_t seq_ = 0;
  Output out_{};
};

}  // namespace omni::allocator

#endif
