#ifndef OMNI_ESTIMATOR_ESTIMATOR_PIPELINE_HPP
#define OMNI_ESTIMATOR_ESTIMATOR_PIPELINE_HPP

// The estimator service on wire types, without DDS: checks every input, follows the clock_id,
// pairs imu with mocap_pose in lockstep, and answers each imu with one vehicle_state
// (DESIGN.md §5 rule 1), even before initialisation or when the imu itself is rejected.
//
// Lockstep (DESIGN.md §5 rule 2): an imu whose mocap_seq has not arrived yet is held, in order,
// until it does (bounded: when the hold is full the oldest goes ahead without waiting, and is
// counted); the filter then fuses exactly the poses up to that seq, so arrival order never
// changes the result. In real time nothing waits: each imu fuses what has arrived.
//
// Only the imu, the HAL's own stream, moves the pipeline to a new clock_id (DESIGN.md §2): a
// pose on another clock (a second mocap source, a process left from another run) is refused,
// not taken as a new time base that would restart the filter in flight. The newest such pose
// is kept, for a new HAL whose first pose overtakes its first imu. Nor does an imu on a new clock
// move it at once: a second HAL started beside the flying one would restart the filter at every
// switch between the two. The new clock is taken once a run of its imu with none on the current
// clock among them is `clock_takeover_imu` long and `clock_takeover_span_ns` wide
// (msg::ClockHandover); until then its imu are refused, and in lockstep answered (rule 1), as
// uninitialised states on their own clock; what the old clock holds is answered at the takeover.
// Poses on the imu's clock that come before its first imu wait for it (as many as the filter
// queues), and that imu judges them: nothing before it could tell a wrong clock's pose from a good
// one.
//
// estimator_status goes out every status_period_ns of imu (data) time, so it is reproducible
// in lockstep and costs nothing per sample.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "omni/estimator/filter_config.hpp"
#include "omni/estimator/input_checks.hpp"
#include "omni/estimator/pose_imu_filter.hpp"
#include "omni/msg/clock_handover.hpp"
#include "omni/msg/imu.hpp"
#include "omni/msg/mocap_pose.hpp"
#include "omni/msg/repeat_filter.hpp"
#include "omni/msg/stamp_order.hpp"
#include "omni/msg/vehicle_state.hpp"

namespace omni::estimator {

struct PipelineConfig {
  FilterConfig filter;
  InputLimits limits;
  std::uint64_t status_period_ns = 100'000'000;  // 10 Hz of data time
  // A pose stamped further ahead of the imu than this is refused (a wrong clock): taken, it would
  // have every good one after it refused as older. It is judged against the next imu, not the
  // newest, since during an imu hole good poses lead by the hole; a hole longer than
  // max_imu_gap_s restarts the filter from them anyway.
  std::uint64_t max_pose_lead_ns = 100'000'000;
  // A HAL swapped in waits a quarter of a second of its own imu (it is on the ground, disarmed, or
  // a hal-px4 restarted, whose new clock restarts the filter anyway). Two HALs speaking at once,
  // whatever their rates within 20 to 1, never leave one of them 20 imu in a row, and a stall of
  // the flying one (hal-sim reports one from 20 ms, and catches up 50 steps at most) is far from
  // 250 ms of the other's.
  std::uint32_t clock_takeover_imu = 20;
  std::uint64_t clock_takeover_span_ns = 250'000'000;
  // In every state: the controller follows one estimator by it (runtime::fresh_clock_id, at the
  // service's start), so a second one started beside the flying one is not flown.
  std::uint32_t source_id = 0;
};

// Where the pipeline's outputs go; main.cpp writes them to the bus, tests collect them.
class PipelineSink {
 public:
  virtual ~PipelineSink() = default;
  virtual void state(const msg::VehicleState& state) = 0;
  virtual void status(const msg::EstimatorStatus& status) = 0;
  // An input was refused; `what` names the stream, `reason` is a static string.
  virtual void rejected(const char* /*what*/, const char* /*reason*/) {}
};

struct PipelineCounters {
  std::uint64_t imu_rejected = 0;
  std::uint64_t mocap_rejected = 0;     // bad values, non-monotonic stamps, a clock not the imu's
  std::uint64_t mocap_not_tracked = 0;  // tracking_valid = false: not fused, not an error
  std::uint64_t clock_changes = 0;
  std::uint64_t imu_other_clock = 0;   // refused: a clock not (yet) taken over
  std::uint64_t held = 0;              // imu held in lockstep for its mocap_pose
  std::uint64_t hold_overflows = 0;    // imu released without its mocap_pose
  std::uint64_t repeats = 0;           // a sample said again by its writer: answered again
  std::uint64_t local_before_imu = 0;  // on_local_pose before the first imu: dropped, not refused
};

class EstimatorPipeline {
 public:
  static constexpr std::size_t kHoldCapacity = 64;

  explicit EstimatorPipeline(const PipelineConfig& config = {}, bool lockstep = false);

  void on_imu(const msg::Imu& imu, PipelineSink& sink);
  void on_mocap(const msg::MocapPose& pose, PipelineSink& sink);
  // A pose stamped on this computer's clock (NatNet, ROS 2; real time only): it is on the imu's
  // time base, whatever clock_id the HAL gave that, and takes it. Before the first imu there is
  // none: it is dropped and counted, not refused, and names no clock, which would otherwise
  // have the first imu refuse every pose before it as on another clock.
  void on_local_pose(msg::MocapPose pose, PipelineSink& sink);

  // Gate rejections included: the count for the health message.
  std::uint64_t rejected_total() const;
  const PipelineCounters& counters() const { return counters_; }
  const PoseImuFilter& filter() const { return filter_; }
  std::uint32_t clock_id() const { return clock_id_; }
  bool lockstep() const { return lockstep_; }

 private:
  bool follow_clock(std::uint32_t clock_id, PipelineSink& sink);
  // False when the imu is on a clock not taken over (yet): refused, and answered in lockstep.
  bool take_clock_of(const msg::Imu& imu, PipelineSink& sink);
  void take_mocap(const msg::MocapPose& pose, PipelineSink& sink);
  void process_imu(const msg::Imu& imu, PipelineSink& sink);
  void queue_pose(const PoseInput& pose, PipelineSink& sink);
  void refuse_pose(const char* reason, PipelineSink& sink);
  void release_held(PipelineSink& sink);
  // Every held imu, whether its pose came or not.
  void answer_held(PipelineSink& sink);
  std::uint64_t pose_lead_limit_ns() const;
  void report_stale(PipelineSink& sink);
  void answer(const msg::Imu& imu, PipelineSink& sink);
  void answer_unestimated(const msg::Imu& imu, PipelineSink& sink);

  PipelineConfig config_;
  bool lockstep_;
  PoseImuFilter filter_;
  PipelineCounters counters_;
  bool have_clock_ = false;
  std::uint32_t clock_id_ = 0;
  msg::ClockHandover handover_;
  bool imu_named_clock_ = false;  // an imu, not only a pose, is on clock_id_
  // The newest pose on a clock the imu has not named (yet): a new HAL's first pose may come
  // before its first imu, and is taken once that imu switches the clock.
  bool has_early_pose_ = false;
  msg::MocapPose early_pose_{};
  // The good poses on the imu's clock before its first imu, or further ahead of the newest imu
  // than the lead, judged against the next imu.
  std::vector<PoseInput> poses_before_imu_;
  // The newest imu and pose heard, and the answer to the newest imu run, for repeats.
  msg::RepeatFilter imu_heard_;
  msg::RepeatFilter pose_heard_;
  bool have_answer_ = false;
  msg::VehicleState last_answer_{};
  // The answer to the newest imu refused for its clock (lockstep), for its repeats.
  bool have_foreign_answer_ = false;
  msg::VehicleState foreign_answer_{};
  msg::StampOrder imu_order_{/*equal_allowed=*/false};
  std::uint64_t newest_mocap_seq_ = 0;
  std::uint64_t stale_reported_ = 0;  // of the filter's stale count
  std::array<msg::Imu, kHoldCapacity> held_{};
  std::size_t held_head_ = 0;
  std::size_t held_count_ = 0;
  std::uint64_t state_seq_ = 0;
  std::uint64_t status_seq_ = 0;
  bool status_due_ = true;
  std::uint64_t last_status_ns_ = 0;
};

}  // namespace omni::estimator

#endif  // OMNI_ESTIMATOR_ESTIMATOR_PIPELINE_HPP
