#include "omni/fly/mission_watch.hpp"

namespace omni::fly {

void MissionWatch::on_status(const msg::ControllerStatus& s) {
  if (s.mission_command_id == 0) return;
  Phase& m = missions_[s.mission_command_id];
  if (s.flight_mode == msg::FLIGHT_MISSION && m.start_ns == 0) m.start_ns = s.hdr.stamp_ns;
  if (s.mission_complete && m.start_ns != 0 && m.end_ns == 0) m.end_ns = s.hdr.stamp_ns;
}

const MissionWatch::Phase& MissionWatch::of_watched() const {
  static const Phase kNone{};
  if (watched_ == 0) return kNone;
  const auto it = missions_.find(watched_);
  return it == missions_.end() ? kNone : it->second;
}

}  // namespace omni::fly
