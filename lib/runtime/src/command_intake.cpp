#include "omni/runtime/command_intake.hpp"

#include "omni/msg/command_check.hpp"
#include "omni/runtime/health_reporter.hpp"

namespace omni::runtime {

CommandIntake::CommandIntake(std::string_view service, HealthReporter* health)
    : service_(service), health_(health) {}

bool CommandIntake::refuses(const msg::Command& cmd, std::optional<msg::CommandAck>& ack) {
  ack.reset();
  if (!addressed_to(cmd, service_)) return false;
  const char* why = msg::command_defect(cmd);
  if (why == nullptr) return false;
  ++malformed_;
  count(cmd, why);
  // An unknown kind is answered only when it named this service, as a known kind the service
  // does not handle is, so that a broadcast of one is not answered by every service at once.
  if (msg::known_command_kind(cmd.kind)) {
    ack = make_ack(cmd, service_, msg::ACK_REJECTED, why);
  } else if (cmd.target.view() == service_) {
    ack = make_ack(cmd, service_, msg::ACK_UNSUPPORTED, why);
  }
  if (ack) remember(*ack);
  return true;
}

namespace {
// An ack carries its command's header, so the two can be matched without the command.
template <class A, class B>
bool same_command(const A& a, const B& b) {
  return a.command_id == b.command_id && a.kind == b.kind && a.hdr.stamp_ns == b.hdr.stamp_ns;
}
}  // namespace

const msg::CommandAck* CommandIntake::answered_before(const msg::Command& cmd) const {
  if (cmd.hdr.stamp_ns == 0) return nullptr;  // unstamped: a retry under the same id is new
  for (std::size_t i = 0; i < answered_count_; ++i) {
    if (same_command(answered_[i], cmd)) return &answered_[i];
  }
  return nullptr;
}

void CommandIntake::remember(const msg::CommandAck& ack) {
  if (ack.hdr.stamp_ns == 0) return;
  for (std::size_t i = 0; i < answered_count_; ++i) {
    if (same_command(answered_[i], ack)) {
      answered_[i] = ack;
      return;
    }
  }
  answered_[answered_next_] = ack;
  answered_next_ = (answered_next_ + 1) % kRemembered;
  if (answered_count_ < kRemembered) ++answered_count_;
}

void CommandIntake::count_bad_request(const msg::Command& cmd, std::string_view why) {
  ++bad_requests_;
  count(cmd, why);
}

void CommandIntake::count(const msg::Command& cmd, std::string_view why) {
  if (health_ != nullptr) health_->count_rejected();
  log_.warn("command {} (kind {}) from '{}' refused: {}", cmd.command_id, cmd.kind,
            cmd.sender.view(), why);
}

}  // namespace omni::runtime
