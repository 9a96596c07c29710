#include "omni/allocator/allocator_pipeline.hpp"

#include "omni/msg/stamp_rules.hpp"

namespace omni::allocator {

AllocatorPipeline::AllocatorPipeline(const model::VehicleSpec& vehicle)
    : rotor_count_(static_cast<std::uint8_t>(vehicle.rotors.size())) {}

const AllocatorPipeline::Output& AllocatorPipeline::on_wrench(const msg::WrenchSetpoint& wrench) {
  msg::ActuatorCommand& cmd = out_.command;
  cmd = msg::ActuatorCommand{};
  cmd.hdr = msg::answering(wrench.hdr, ++seq_);
  cmd.rotor_count = rotor_count_;
  cmd.armed = false;
  cmd.allocator.assign("none");

  msg::AllocatorStatus& status = out_.status;
  status = msg::AllocatorStatus{};
  status.hdr = cmd.hdr;
  status.allocator.assign("none");
  status.rotor_count = rotor_count_;
  // Nothing is allocated, so all of the demand is unallocated.
  status.unallocated_force_frd_n = wrench.force_frd_n;
  status.unallocated_torque_frd_nm = wrench.torque_frd_nm;
  return out_;
}

}  // namespace omni::allocator
