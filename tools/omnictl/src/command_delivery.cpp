#include "omni/ctl/command_delivery.hpp"

namespace omni::ctl {

CommandDelivery::CommandDelivery(const CommandRequest& req, Clock::time_point sent,
                                 Clock::time_point deadline)
    : command_(req.command),
      acks_(req.command.command_id, req.primary, req.hal_answers),
      sent_(sent),
      deadline_(deadline),
      next_resend_(sent + kResendPeriod) {}

void CommandDelivery::on_command(const msg::Command& cmd) {
  // Heard after the first write (omnictl hands none over before): the reader is volatile, so
  // only one already in flight then could be older, and stopping for it is on the safe side.
  // Stamps are not compared: another host's monotonic clock says nothing about this one's.
  if (cmd.command_id == command_.command_id || overtaken_) return;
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
