#ifndef OMNI_RUNTIME_COMMAND_INTAKE_HPP
#define OMNI_RUNTIME_COMMAND_INTAKE_HPP

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "omni/msg/command.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/logging.hpp"

namespace omni::runtime {

class HealthReporter;

// A service's door for `command`. A malformed command (msg::command_defect) addressed to it is
// refused before the service judges it, counted as a rejected input in its health and logged at
// a bounded rate, as every other input is; the sender still gets its ack. The service then
// judges only what the command asks. A malformed broadcast of a known kind is refused by every
// service it reaches, whether or not that service handles the kind: what it asks cannot be read,
// so no service can say it is not its own.
//
// A sender says a command again until it hears an answer (omnictl does, when a reader matched
// late), so a command heard before (the same command_id, kind and stamp) is the same request, not
// a second one: it gets the newest answer this service gave it, and nothing more is done. An
// unstamped command (stamp 0: a test's or a bench's, retried under the same id) is always new. To
// the HAL a repeated arm would otherwise be a second arm, refused as busy while PX4 answers the
// first.
class CommandIntake {
 public:
  // `health` may be null (tests); the count is kept here as well.
  CommandIntake(std::string_view service, HealthReporter* health);

  // The ack this service owes `cmd`, if any, as runtime::answer_command gives it.
  // A repeat gets the answer it had, without the judge.
  template <class Judge>
  std::optional<msg::CommandAck> answer(const msg::Command& cmd, Judge&& judge) {
    if (const msg::CommandAck* before = answered_before(cmd)) return *before;
    std::optional<msg::CommandAck> ack;
    if (!refuses(cmd, ack)) ack = answer_command(cmd, service_, judge);
    if (ack) remember(*ack);
    return ack;
  }

  // The newest answer this service gave `cmd`, if it has heard it before; null otherwise.
  const msg::CommandAck* answered_before(const msg::Command& cmd) const;
  // True when `cmd` was answered before; that answer is handed to `send` again. For a service
  // that answers some commands its own way, first thing at the door.
  template <class Send>
  requires std::invocable<Send&, const msg::CommandAck&>
  bool repeats(const msg::Command& cmd, Send&& send) const {
    const msg::CommandAck* before = answered_before(cmd);
    if (before == nullptr) return false;
    send(*before);
    return true;
  }
  // Every answer a service gives its own way goes through here (answer and refuses do it
  // themselves), so that a repeat gets the newest: IN_PROGRESS until the final one replaces it.
  void remember(const msg::CommandAck& ack);

  // True when `cmd` is addressed here and malformed (then counted and logged); `ack` is then the
  // sender's answer, if it is owed one. For a service that answers some commands its own way.
  bool refuses(const msg::Command& cmd, std::optional<msg::CommandAck>& ack);
  // The same, handing the ack it owes to `send` (a publisher's write): one line at the door.
  template <class Send>
  requires std::invocable<Send&, const msg::CommandAck&>
  bool refuses(const msg::Command& cmd, Send&& send) {
    std::optional<msg::CommandAck> ack;
    if (!refuses(cmd, ack)) return false;
    if (ack) send(*ack);
    return true;
  }

  // A command that reads, but asks for what cannot be (a parameter outside its range, a rotor
  // the vehicle lacks, an allocator the service does not have): as bad an input as a malformed
  // one, so counted and logged the same way. The service's judge calls it once it has found the
  // request so; a refusal for the vehicle's state (armed, not flying) is no bad input.
  void count_bad_request(const msg::Command& cmd, std::string_view why);

  std::uint64_t malformed() const { return malformed_; }
  std::uint64_t bad_requests() const { return bad_requests_; }

 private:
  void count(const msg::Command& cmd, std::string_view why);

  // The answers to the last commands heard, newest last; a sender waits seconds at most for an
  // answer, and a service hears a handful of commands in that time.
  static constexpr std::size_t kRemembered = 16;
  std::array<msg::CommandAck, kRemembered> answered_{};
  std::size_t answered_count_ = 0;
  std::size_t answered_next_ = 0;

  std::string service_;
  HealthReporter* health_;
  std::uint64_t malformed_ = 0;
  std::uint64_t bad_requests_ = 0;
  RateLimitedLog log_;
};

}  // namespace omni::runtime

#endif
