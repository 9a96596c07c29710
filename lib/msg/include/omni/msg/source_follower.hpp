#ifndef OMNI_MSG_SOURCE_FOLLOWER_HPP
#define OMNI_MSG_SOURCE_FOLLOWER_HPP

#include <cstdint>

#include "omni/msg/clock_handover.hpp"
#include "omni/msg/missed_step.hpp"

namespace omni::msg {

// The one source a stage follows on a stream that a second writer may share: a second controller
// beside the flying one answers the same states, a second estimator the same imu, and a stage
// that took both flew whichever sample came first (the allocator, the motors-off wrench of a
// disarmed controller; the controller, an uninitialised estimator's state). The first sample's
// source is followed; another source is taken over only by msg::ClockHandover's run (the one
// before it fell silent: the launcher's restart), and a sample refused meanwhile is answered only
// in lockstep once the followed source has missed a step (msg::MissedStep).
class SourceFollower {
 public:
  SourceFollower(std::uint32_t takeover_samples, std::uint64_t takeover_span_ns)
      : handover_(takeover_samples, takeover_span_ns) {}

  // Whether the sample is taken: from the followed source, or from one that takes over from it.
  bool follows(std::uint32_t source_id, std::uint32_t clock_id, std::uint64_t stamp_ns) {
    if (followed_ &&
        handover_.judge(source_id_, source_id, stamp_ns) == ClockHandover::Verdict::kWaiting) {
      refused_id_ = source_id;
      return false;
    }
    followed_ = true;
    source_id_ = source_id;
    missed_.followed(clock_id, stamp_ns);
    return true;
  }
  // A sample follows() refused: whether a lockstep stage answers it.
  bool answer_refused(std::uint32_t clock_id, std::uint64_t stamp_ns) {
    return missed_.other(clock_id, stamp_ns);
  }
  std::uint32_t source_id() const { return source_id_; }
  // The source of the last sample refused (0: none yet), for the service to name a second writer.
  std::uint32_t refused_source_id() const { return refused_id_; }

 private:
  ClockHandover handover_;
  MissedStep missed_;
  bool followed_ = false;
  std::uint32_t source_id_ = 0;
  std::uint32_t refused_id_ = 0;
};

}  // namespace omni::msg

#endif  // OMNI_MSG_SOURCE_FOLLOWER_HPP
