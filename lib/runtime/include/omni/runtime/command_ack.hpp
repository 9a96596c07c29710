#ifndef OMNI_RUNTIME_COMMAND_ACK_HPP
#define OMNI_RUNTIME_COMMAND_ACK_HPP

#include <string_view>

#include "omni/msg/command.hpp"

namespace omni::runtime {

// A command with an empty target is for every service.
inline bool addressed_to(const msg::Command& cmd, std::string_view service) {
  return cmd.target.empty() || cmd.target.view() == service;
}

inline msg::CommandAck make_ack(const msg::Command& cmd, std::string_view responder,
                                std::uint8_t result, std::string_view reason) {
  msg::CommandAck ack;
  ack.hdr = cmd.hdr;
  ack.command_id = cmd.command_id;
  ack.responder.assign(responder);
  ack.kind = cmd.kind;
  ack.result = result;
  ack.reason.assign(reason);
  return ack;
}

}  // namespace omni::runtime

#endif
