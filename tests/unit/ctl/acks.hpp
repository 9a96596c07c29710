#ifndef OMNI_TESTS_UNIT_CTL_ACKS_HPP
#define OMNI_TESTS_UNIT_CTL_ACKS_HPP

#include <cstdint>

#include "omni/msg/command.hpp"

namespace omni::ctl::test {

// An ack as `who` sends it for command `id`.
inline msg::CommandAck ack(std::uint64_t id, const char* who, std::uint8_t result,
                           const char* why = "") {
  msg::CommandAck a;
  a.command_id = id;
  a.responder.assign(who);
  a.result = result;
  a.reason.assign(why);
  return a;
}

}  // namespace omni::ctl::test

#endif  // OMNI_TESTS_UNIT_CTL_ACKS_HPP
