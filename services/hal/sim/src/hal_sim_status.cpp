#include "omni/hal_sim/hal_sim_status.hpp"

namespace omni::hal_sim {

HalSimStatus::HalSimStatus(const model::VehicleSpec& vehicle) {
  status_.hal_kind = msg::HAL_SIM;
  status_.ready = false;
  status_.armed = false;
  status_.link_ok = true;
  status_.on_ground = true;
  status_.failsafe = msg::FAILSAFE_NONE;
  status_.battery_remaining = -1.0;
  status_.rotor_count = static_cast<std::uint8_t>(vehicle.rotors.size());
}

const msg::HalStatus& HalSimStatus::status(std::uint64_t stamp_ns) {
  status_.hdr.stamp_ns = stamp_ns;
  status_.hdr.origin_ns = stamp_ns;
  ++status_.hdr.seq;
  return status_;
}

std::uint8_t HalSimStatus::judge(const msg::Command& cmd, const char*& reason) const {
  switch (cmd.kind) {
    case msg::CMD_ARM:
      reason = "the physics is not implemented yet";
      return msg::ACK_REJECTED;
    case msg::CMD_DISARM:
    case msg::CMD_KILL:
      reason = "already disarmed";
      return msg::ACK_ACCEPTED;
    default:
      reason = "not a HAL command";
      return msg::ACK_UNSUPPORTED;
  }
}

}  // namespace omni::hal_sim
