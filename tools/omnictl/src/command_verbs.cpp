#include "omni/ctl/command_verbs.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "omni/msg/service_names.hpp"
#include "omni/msg/wrench_setpoint.hpp"

namespace omni::ctl {

namespace {

void expect_args(const std::string& verb, const std::vector<std::string>& args, std::size_t lo,
                 std::size_t hi, const char* usage) {
  if (args.size() < lo || args.size() > hi)
    throw std::invalid_argument("usage: omnictl " + verb + (usage[0] ? " " : "") + usage);
}

void set_text(msg::Command& c, const std::string& text, const char* what) {
  if (text.size() > c.text.capacity()) {
    throw std::invalid_argument(std::string(what) + " longer than " +
                                std::to_string(c.text.capacity()) + " characters");
  }
  c.text.assign(text);
}

}  // namespace

double parse_number(const std::string& text, const char* what) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    throw std::invalid_argument(std::string(what) + ": not a finite number: '" + text + "'");
  return v;
}

CommandRequest make_request(const std::string& verb, const std::vector<std::string>& args,
                            std::uint64_t command_id) {
  CommandRequest r;
  msg::Command& c = r.command;
  c.command_id = command_id;
  c.sender.assign("omnictl");
  r.primary = "controller";
  c.target.assign("controller");
  if (verb == "arm" || verb == "disarm" || verb == "kill") {
    expect_args(verb, args, 0, 0, "");
    c.kind = verb == "arm" ? msg::CMD_ARM : verb == "disarm" ? msg::CMD_DISARM : msg::CMD_KILL;
    c.target.assign("");  // the HAL arms and stops its motors too
    r.hal_answers = true;
  } else if (verb == "takeoff") {
    expect_args(verb, args, 0, 1, "[HEIGHT_M]");
    c.kind = msg::CMD_TAKEOFF;
    if (!args.empty()) {
      c.param[0] = parse_number(args[0], "height");
      if (c.param[0] <= 0.0) throw std::invalid_argument("height: must be positive");
    }
  } else if (verb == "land" || verb == "hold") {
    expect_args(verb, args, 0, 0, "");
    c.kind = verb == "land" ? msg::CMD_LAND : msg::CMD_HOLD;
  } else if (verb == "mission") {
    expect_args(verb, args, 1, 1, "FILE");
    c.kind = msg::CMD_MISSION;
    // The controller reads the file, maybe from another working directory.
    set_text(c, std::filesystem::absolute(args[0]).lexically_normal().string(), "mission path");
  } else if (verb == "mode") {
    expect_args(verb, args, 1, 1, "omni|conventional");
    c.kind = msg::CMD_SET_MODE;
    if (args[0] == "omni") {
      c.param[0] = msg::CONTROL_MODE_OMNI;
    } else if (args[0] == "conventional") {
      c.param[0] = msg::CONTROL_MODE_CONVENTIONAL;
    } else {
      throw std::invalid_argument("mode: expected omni or conventional, got '" + args[0] + "'");
    }
  } else if (verb == "param") {
    expect_args(verb, args, 2, 2, "NAME VALUE");
    c.kind = msg::CMD_SET_PARAM;
    set_text(c, args[0], "parameter name");
    c.param[0] = parse_number(args[1], "value");
  } else if (verb == "allocator") {
    expect_args(verb, args, 1, 1, "NAME");
    c.kind = msg::CMD_SET_ALLOCATOR;
    set_text(c, args[0], "allocator name");
    c.target.assign("allocator");
    r.primary = "allocator";
  } else {
    throw std::invalid_argument("unknown command verb '" + verb + "'");
  }
  return r;
}

const char* ack_result_name(std::uint8_t result) {
  switch (result) {
    case msg::ACK_ACCEPTED:
      return "ACCEPTED";
    case msg::ACK_REJECTED:
      return "REJECTED";
    case msg::ACK_FAILED:
      return "FAILED";
    case msg::ACK_IN_PROGRESS:
      return "IN_PROGRESS";
    case msg::ACK_UNSUPPORTED:
      return "UNSUPPORTED";
    default:
      return "?";
  }
}

const char* verb_name(std::uint8_t kind) {
  switch (kind) {
    case msg::CMD_ARM:
      return "arm";
    case msg::CMD_DISARM:
      return "disarm";
    case msg::CMD_TAKEOFF:
      return "takeoff";
    case msg::CMD_LAND:
      return "land";
    case msg::CMD_HOLD:
      return "hold";
    case msg::CMD_MISSION:
      return "mission";
    case msg::CMD_SET_ALLOCATOR:
      return "allocator";
    case msg::CMD_SET_MODE:
      return "mode";
    case msg::CMD_KILL:
      return "kill";
    case msg::CMD_SET_PARAM:
      return "param";
    case msg::CMD_ACTUATOR_TEST:
      return "actuator-test";
    default:
      return "command";
  }
}

bool AckCollector::on_ack(const msg::CommandAck& ack) {
  if (ack.command_id != id_) return false;
  // A re-sent command may be answered twice; the first answer stands, except that a final
  // answer replaces an IN_PROGRESS one (hal-px4 answers so while it waits for PX4).
  bool replaced = false;
  for (auto& seen : acks_) {
    if (seen.responder.view() != ack.responder.view()) continue;
    if (seen.result != msg::ACK_IN_PROGRESS || ack.result == msg::ACK_IN_PROGRESS) return true;
    seen = ack;
    replaced = true;
  }
  if (!replaced) acks_.push_back(ack);
  const bool refused = ack.result == msg::ACK_REJECTED || ack.result == msg::ACK_FAILED ||
                       (ack.result == msg::ACK_UNSUPPORTED && ack.responder.view() == primary_);
  anyone_refused_ = anyone_refused_ || refused;
  if (ack.responder.view() == primary_) primary_heard_ = true;
  if (ack.responder.view().starts_with(msg::kHalNamePrefix)) {
    hal_heard_ = true;
    hal_answered_ = hal_answered_ || ack.result != msg::ACK_IN_PROGRESS;
    hal_refused_ = hal_refused_ || refused;
  }
  if (ack.responder.view() == primary_ && ack.result != msg::ACK_IN_PROGRESS) {
    primary_answered_ = true;
    primary_accepted_ = ack.result == msg::ACK_ACCEPTED;
  }
  return true;
}

bool AckCollector::settled() const {
  if (!primary_answered_ || any_in_progress()) return false;
  return !primary_accepted_ || !hal_answers_ || hal_answered_;
}

bool AckCollector::any_in_progress() const {
  for (const auto& a : acks_) {
    if (a.result == msg::ACK_IN_PROGRESS) return true;
  }
  return false;
}

int AckCollector::exit_code() const {
  if (anyone_refused_) return kRefused;
  if (!primary_answered_ || any_in_progress()) return kNoAnswer;
  if (!primary_accepted_) return kRefused;
  return hal_answers_ && !hal_answered_ ? kNoAnswer : kAccepted;
}

std::string AckCollector::report() const {
  std::ostringstream out;
  for (const auto& a : acks_) {
    out << a.responder.view() << ": " << ack_result_name(a.result);
    if (!a.reason.empty()) out << " (" << a.reason.view() << ")";
    out << "\n";
  }
  if (!primary_answered_) out << "no answer from " << primary_ << " (timed out)\n";
  if (hal_answers_ && !hal_heard_) out << "no answer from a HAL (hal-sim, hal-px4) (timed out)\n";
  for (const auto& a : acks_) {
    if (a.result == msg::ACK_IN_PROGRESS) {
      out << "no final answer from " << a.responder.view() << " (still IN_PROGRESS; timed out)\n";
    }
  }
  return out.str();
}

}  // namespace omni::ctl
