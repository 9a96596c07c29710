#include "omni/ctl/command_delivery.hpp"

#include <algorithm>

namespace omni::ctl {

CommandDelivery::CommandDelivery(const CommandRequest& req, Clock::time_point sent,
                                 Clock::time_point deadline)
    : command_(req.command),
      acks_(req.command.command_id, req.primary, req.hal_answers),
      sent_(sent),
      deadline_(deadline),
      next_resend_(sent + kResendPeriod) {}

bool CommandDelivery::overtakes(std::uint8_t kind) {
  switch (kind) {
    case msg::CMD_ARM:
    case msg::CMD_DISARM:
    case msg::CMD_KILL:
    case msg::CMD_TAKEOFF:
    case msg::CMD_LAND:
    case msg::CMD_HOLD:
    case msg::CMD_MISSION:
    case msg::CMD_OFFBOARD:
    case msg::CMD_SET_MODE:
      return true;
    default:
      return false;
  }
}

void CommandIds::add(std::uint64_t id) {
  if (ids_.size() < kMax && !contains(id)) ids_.push_back(id);
}

bool CommandIds::contains(std::uint64_t id) const {
  return std::find(ids_.begin(), ids_.end(), id) != ids_.end();
}

void CommandDelivery::older(std::uint64_t command_id) {
  older_.add(command_id);
}

void CommandDelivery::on_command(const msg::Command& cmd, Clock::time_point now) {
  // Stamps are not compared: another host's monotonic clock says nothing about this one's. What
  // was heard before the first write is older (omnictl hands it over through older()), and so is
  // a re-send whose count says it was first written before; what was in flight then and comes
  // after counts as newer, which stops the re-sends.
  if (cmd.command_id == command_.command_id || overtaken_ || !overtakes(cmd.kind)) return;
  if (older_.contains(cmd.command_id)) return;
  // Bounded: a seq from anything else on the graph must not overflow the arithmetic below.
  const std::uint64_t writes = std::clamp<std::uint64_t>(cmd.hdr.seq, 1, 1000);
  if (now - static_cast<std::int64_t>(writes - 1) * kResendPeriod <= sent_) {
    older(cmd.command_id);
    return;
  }
  overtaken_ = true;
  overtaken_by_ =
      std::string(verb_name(cmd.kind)) + " from '" + std::string(cmd.sender.view()) + "'";
}

bool CommandDelivery::resend_due(Clock::time_point now) {
  if (now < next_resend_ || now >= deadline_) return false;
  if (overtaken_ && command_.kind != msg::CMD_KILL) return false;
  const bool hal_window = command_.kind != msg::CMD_ARM || now < sent_ + kArmHalWindow;
  if (acks_.primary_heard() && !(acks_.hal_unheard() && hal_window)) return false;
  next_resend_ = now + kResendPeriod;
  return true;
}

bool CommandDelivery::finished(Clock::time_point now) {
  if (now >= deadline_) return true;
  if (acks_.settled() && linger_until_ == Clock::time_point{}) linger_until_ = now + kLinger;
  // A responder still working (IN_PROGRESS) is waited for, up to the deadline.
  return linger_until_ != Clock::time_point{} && now >= linger_until_ && !acks_.any_in_progress();
}

bool CommandDelivery::take_back_arm() const {
  return command_.kind == msg::CMD_ARM && acks_.exit_code() != kAccepted && !acks_.hal_refused() &&
         !overtaken_;
}

std::string CommandDelivery::report() const {
  std::string out = acks_.report();
  if (overtaken_) {
    out += "a newer command came (" + overtaken_by_ + ")";
    out += command_.kind == msg::CMD_KILL ? ": the kill was still said again\n"
                                          : ": this one was not said again after it\n";
  }
  return out;
}

}  // namespace omni::ctl
