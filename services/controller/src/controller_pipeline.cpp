#include "omni/controller/controller_pipeline.hpp"

#include "omni/msg/stamp_rules.hpp"

namespace omni::controller {

msg::WrenchSetpoint ControllerPipeline::on_state(const msg::VehicleState& state) {
  msg::WrenchSetpoint w;
  w.hdr = msg::answering(state.hdr, ++seq_);
  w.control_mode = msg::CONTROL_MODE_OMNI;
  w.status = msg::WRENCH_DISARMED;
  w.armed = false;
  return w;
}

std::uint8_t ControllerPipeline::judge(const msg::Command& cmd, const char*& reason) const {
  switch (cmd.kind) {
    case msg::CMD_DISARM:
    case msg::CMD_KILL:
      reason = "already disarmed";
      return msg::ACK_ACCEPTED;
    case msg::CMD_ARM:
    case msg::CMD_TAKEOFF:
    case msg::CMD_LAND:
    case msg::CMD_HOLD:
    case msg::CMD_MISSION:
    case msg::CMD_SET_MODE:
    case msg::CMD_SET_PARAM:
    case msg::CMD_OFFBOARD:
      reason = "the control laws are not implemented yet";
      return msg::ACK_REJECTED;
    default:
      reason = "not a controller command";
      return msg::ACK_UNSUPPORTED;
  }
}

}  // namespace omni::controller
