#ifndef OMNI_CTL_COMMAND_DELIVERY_HPP
#define OMNI_CTL_COMMAND_DELIVERY_HPP

// When omnictl says one command again, and when it stops listening for its answers. It reads the
// acks and the other commands on the graph, and the time it is given: no DDS and no clock of its
// own, so every decision can be tested as it is made.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "omni/ctl/command_verbs.hpp"
#include "omni/msg/command.hpp"

namespace omni::ctl {

// Commands known by id, a handful at most (the other terminals' commands in the second before a
// first write): bounded, so that a flood of them on the graph costs nothing past the bound.
class CommandIds {
 public:
  static constexpr std::size_t kMax = 64;
  void add(std::uint64_t id);
  bool contains(std::uint64_t id) const;
  const std::vector<std::uint64_t>& ids() const { return ids_; }

 private:
  std::vector<std::uint64_t> ids_;
};

class CommandDelivery {
 public:
  using Clock = std::chrono::steady_clock;

  // A reader discovered late misses the first write, so the command goes again every
  // kResendPeriod until the primary (and for arm, disarm and kill a HAL) has heard it. Every
  // service answers a repeat with the answer it gave the first (runtime::CommandIntake).
  static constexpr auto kResendPeriod = std::chrono::milliseconds(500);
  // An arm goes again for a HAL only this long: the controller takes back an arm its HAL has not
  // followed in 3 s, and a HAL arming after that would be armed alone.
  static constexpr auto kArmHalWindow = std::chrono::seconds(2);
  // Once every answer that decides is in, the others (the allocator's, a second HAL's) get this.
  static constexpr auto kLinger = std::chrono::milliseconds(300);

  // `sent` is when the command was first written.
  CommandDelivery(const CommandRequest& req, Clock::time_point sent, Clock::time_point deadline);

  // Any ack on the graph; those of other commands are ignored.
  void on_ack(const msg::CommandAck& ack) { acks_.on_ack(ack); }
  // Any command on the graph, this one's own writes included, heard at `now`. omnictl counts its
  // writes of one command in hdr.seq (services match a repeat by id, kind and stamp): one heard
  // first with seq n was first written at least (n - 1) re-send periods before, and if that was
  // before this one's first write, it is older (another terminal's command, still being said again
  // for a HAL, whose reader matched this one's writer late).
  void on_command(const msg::Command& cmd, Clock::time_point now);
  // The kinds that can overtake: an operator command that arms, disarms or flies.
  static bool overtakes(std::uint8_t kind);
  // A command heard before this one was first written: older, whenever it is said again (another
  // terminal's command, still being re-sent).
  void older(std::uint64_t command_id);

  // True when the command is to be written again now.
  bool resend_due(Clock::time_point now);
  // True when omnictl can stop listening and report.
  bool finished(Clock::time_point now);

  // A failed arm is taken back with a disarm: the HAL and the controller judge an arm apart, and
  // armed alone a HAL idles its motors (hal-px4: holds PX4 armed in offboard) for a flight nobody
  // will command. Not when a HAL refused (its motors are not armed), and not when someone gave a
  // command after this one: that command is theirs to stand (a disarm of ours would disarm their
  // arm, or reach their HAL in flight).
  bool take_back_arm() const;

  // Another operator command that arms, disarms or flies (not a parameter, an allocator, an
  // actuator test or omni-fly's run-until) came after this one was first sent. From then on this
  // one is not said again, kill apart: repeated, it would put an older request back in front of a
  // newer one (an arm after another terminal's kill, to a HAL that missed the first arm, armed its
  // motors again).
  bool overtaken() const { return overtaken_; }
  const AckCollector& acks() const { return acks_; }
  // The collector's report, and a line for a command that was overtaken.
  std::string report() const;
  int exit_code() const { return acks_.exit_code(); }

 private:
  msg::Command command_;
  AckCollector acks_;
  Clock::time_point sent_;
  Clock::time_point deadline_;
  Clock::time_point next_resend_;
  Clock::time_point linger_until_{};
  bool overtaken_ = false;
  std::string overtaken_by_;
  CommandIds older_;
};

}  // namespace omni::ctl

#endif
