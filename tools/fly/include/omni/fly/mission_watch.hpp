#ifndef OMNI_FLY_MISSION_WATCH_HPP
#define OMNI_FLY_MISSION_WATCH_HPP

#include <cstdint>
#include <map>

#include "omni/msg/controller_status.hpp"

namespace omni::fly {

// When the controller's statuses first said each mission was flying, and first said it was
// done: the mission phase a flight's metrics cover. Kept for every mission from the first
// status on, watched or not, because the controller says a mission has started before it
// acknowledges the command, so that status can come before the ack that names the mission.
class MissionWatch {
 public:
  void on_status(const msg::ControllerStatus& s);
  // The mission of this command is the flight's; 0 before its start or end is known.
  void watch(std::uint64_t command_id) { watched_ = command_id; }
  std::uint64_t start_ns() const { return of_watched().start_ns; }
  std::uint64_t end_ns() const { return of_watched().end_ns; }

 private:
  struct Phase {
    std::uint64_t start_ns = 0;
    std::uint64_t end_ns = 0;
  };
  const Phase& of_watched() const;

  std::uint64_t watched_ = 0;
  std::map<std::uint64_t, Phase> missions_;
};

}  // namespace omni::fly

#endif  // OMNI_FLY_MISSION_WATCH_HPP
