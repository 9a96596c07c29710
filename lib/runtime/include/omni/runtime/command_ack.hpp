#ifndef OMNI_RUNTIME_COMMAND_ACK_HPP
#define OMNI_RUNTIME_COMMAND_ACK_HPP

#include <cstdint>
#include <optional>
#include <string_view>

#include "omni/msg/command.hpp"

namespace omni::runtime {

// A command with an empty target is for every service.
inline bool addressed_to(const msg::Command& cmd, std::string_view service) {
  return cmd.target.empty() || cmd.target.view() == service;
}

// A command from an operator tool (omnictl, omni-fly, a test or a bench); an empty target
// is every service. Each try of a command gets its own id, so its acks can be told apart.
inline msg::Command make_command(std::uint64_t id, std::string_view sender, std::string_view target,
                                 std::uint8_t kind, double p0 = 0.0, std::string_view text = {}) {
  msg::Command c{};
  c.command_id = id;
  c.sender.assign(sender);
  c.target.assign(target);
  c.kind = kind;
  c.param[0] = p0;
  c.text.assign(text);
  return c;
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

// The ack a service owes a command, if any. `judge(cmd, reason)` returns an
// ACK_* result and points `reason` at its text. A command the service does
// not handle (ACK_UNSUPPORTED) is answered only when it was addressed to this
// service by name, so a broadcast gets one ack from each service it concerns.
template <class Judge>
std::optional<msg::CommandAck> answer_command(const msg::Command& cmd, std::string_view service,
                                              Judge&& judge) {
  if (!addressed_to(cmd, service)) return std::nullopt;
  const char* reason = "";
  const std::uint8_t result = judge(cmd, reason);
  if (result == msg::ACK_UNSUPPORTED && cmd.target.view() != service) return std::nullopt;
  return make_ack(cmd, service, result, reason);
}

}  // namespace omni::runtime

#endif
