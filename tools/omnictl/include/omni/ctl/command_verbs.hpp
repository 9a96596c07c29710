#ifndef OMNI_CTL_COMMAND_VERBS_HPP
#define OMNI_CTL_COMMAND_VERBS_HPP

// omnictl's command verbs: what each sends on `command`, whom it waits for,
// and how the acks that come back decide its exit status.
//
//   arm, disarm, kill       broadcast (the HAL acts on them too); primary: controller
//   takeoff [h], land, hold, mission FILE, mode omni|conventional, param NAME VALUE
//                           to the controller
//   allocator NAME          CMD_SET_ALLOCATOR to the allocator
//
// Exit status: 0 when the primary responder accepted and nobody rejected or
// failed; 1 when someone refused; 4 when the primary did not answer in time.

#include <cstdint>
#include <string>
#include <vector>

#include "omni/msg/command.hpp"

namespace omni::ctl {

inline constexpr int kAccepted = 0;
inline constexpr int kRefused = 1;
inline constexpr int kBadArguments = 2;
inline constexpr int kNoAnswer = 4;

struct CommandRequest {
  msg::Command command{};
  std::string primary;  // the responder whose ack decides
  // arm, disarm, kill: a HAL (hal-sim, hal-px4) answers too, and its silence is no success. A HAL
  // whose reader matched after the first send missed it, and the arm looked done (the controller
  // accepted) with the motors never armed; the controller then gave up the take-off.
  bool hal_answers = false;
};

// Builds the request for a verb and its arguments; throws
// std::invalid_argument with a message for the user on bad arguments.
CommandRequest make_request(const std::string& verb, const std::vector<std::string>& args,
                            std::uint64_t command_id);

const char* ack_result_name(std::uint8_t result);
// The verb that sends a command of `kind` ("arm", "actuator-test"), or "command" for a kind only
// a tool sends (omni-fly's sim-run-until) or none knows.
const char* verb_name(std::uint8_t kind);

// A verb's numeric argument: the whole text a finite number, or std::invalid_argument naming
// `what` ("height: not a finite number: 'x'").
double parse_number(const std::string& text, const char* what);

// The acks of one command, as they come.
class AckCollector {
 public:
  AckCollector(std::uint64_t command_id, std::string primary, bool hal_answers = false)
      : id_(command_id), primary_(std::move(primary)), hal_answers_(hal_answers) {}
  // Returns false for an ack of another command.
  bool on_ack(const msg::CommandAck& ack);
  bool primary_answered() const { return primary_answered_; }
  // Anything from the primary, IN_PROGRESS included: a re-send from then on would reach a
  // service still working on the first (hal-px4 waiting for PX4) as a new command.
  bool primary_heard() const { return primary_heard_; }
  // A command a HAL answers, that no HAL has heard yet, and that the primary has not refused: a
  // re-send after a refusal would only have the HAL act alone (arm motors the controller will
  // not fly).
  bool hal_unheard() const {
    return hal_answers_ && !hal_heard_ && !(primary_answered_ && !primary_accepted_);
  }
  // Every answer that decides is in: the primary's and, unless it refused, a HAL's; none of them
  // still IN_PROGRESS.
  bool settled() const;
  // A HAL refused: after a failed arm, its motors are not armed.
  bool hal_refused() const { return hal_refused_; }
  // A responder that said IN_PROGRESS and has not given its final answer yet.
  bool any_in_progress() const;
  // Success needs every IN_PROGRESS answered: one still open is no answer (kNoAnswer).
  int exit_code() const;
  // One line per responder: "controller: ACCEPTED (reason)"; then a line
  // naming the primary when it never answered.
  std::string report() const;

 private:
  std::uint64_t id_;
  std::string primary_;
  bool primary_answered_ = false;
  bool primary_heard_ = false;
  bool hal_answers_;
  bool hal_heard_ = false;
  bool hal_answered_ = false;
  bool hal_refused_ = false;
  bool primary_accepted_ = false;
  bool anyone_refused_ = false;
  std::vector<msg::CommandAck> acks_;
};

}  // namespace omni::ctl

#endif
