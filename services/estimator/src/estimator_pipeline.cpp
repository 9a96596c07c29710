#include "omni/estimator/estimator_pipeline.hpp"

#include <array>

#include "omni/msg/stamp_rules.hpp"

namespace omni::estimator {
namespace {

std::uint8_t wire_status(EstimateStatus s) {
  switch (s) {
    case EstimateStatus::kOk:
      return msg::ESTIMATE_OK;
    case EstimateStatus::kDegraded:
      return msg::ESTIMATE_DEGRADED;
    case EstimateStatus::kLost:
      return msg::ESTIMATE_LOST;
    case EstimateStatus::kUninitialised:
      break;
  }
  return msg::ESTIMATE_UNINITIALISED;
}

constexpr const char* kPoseTooFarAhead = "stamp too far ahead of the imu";
constexpr const char* kImuOtherClock =
    "clock_id not taken over: the current clock's imu still come, or too few of this one's yet";

PoseInput pose_input(const msg::MocapPose& pose) {
  PoseInput in;
  in.stamp_ns = pose.hdr.stamp_ns;
  in.seq = pose.hdr.seq;
  in.position_ned_m =
      Eigen::Vector3d(pose.position_ned_m[0], pose.position_ned_m[1], pose.position_ned_m[2]);
  in.attitude = Eigen::Quaterniond(pose.attitude_wxyz[0], pose.attitude_wxyz[1],
                                   pose.attitude_wxyz[2], pose.attitude_wxyz[3])
                    .normalized();
  return in;
}

void put3(std::array<double, 3>& out, const Eigen::Vector3d& v) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

}  // namespace

EstimatorPipeline::EstimatorPipeline(const PipelineConfig& config, bool lockstep)
    : config_(config),
      lockstep_(lockstep),
      filter_(config.filter),
      handover_(config.clock_takeover_imu, config.clock_takeover_span_ns) {
  poses_before_imu_.reserve(config.filter.pending_poses);
}

std::uint64_t EstimatorPipeline::rejected_total() const {
  return counters_.imu_rejected + counters_.imu_other_clock + counters_.mocap_rejected +
         filter_.counters().gated + filter_.counters().stale;
}

bool EstimatorPipeline::follow_clock(std::uint32_t clock_id, PipelineSink& sink) {
  if (!have_clock_) {
    have_clock_ = true;
    clock_id_ = clock_id;
    return false;
  }
  if (clock_id == clock_id_) return false;
  // Whatever waits belongs to the old time base: answer it (rule 1), then start over.
  answer_held(sink);
  ++counters_.clock_changes;
  clock_id_ = clock_id;
  filter_.restart();
  imu_order_.restart();
  for (std::size_t n = poses_before_imu_.size(); n > 0; --n) {
    refuse_pose("clock_id is not the imu's", sink);
  }
  poses_before_imu_.clear();
  newest_mocap_seq_ = 0;
  status_due_ = true;
  if (has_early_pose_) {
    has_early_pose_ = false;
    if (early_pose_.hdr.clock_id == clock_id) {
      take_mocap(early_pose_, sink);
    } else {
      refuse_pose("clock_id is not the imu's", sink);
    }
  }
  return true;
}

void EstimatorPipeline::answer_held(PipelineSink& sink) {
  while (held_count_ > 0) {
    process_imu(held_[held_head_], sink);
    held_head_ = (held_head_ + 1) % kHoldCapacity;
    --held_count_;
  }
}

bool EstimatorPipeline::take_clock_of(const msg::Imu& imu, PipelineSink& sink) {
  // A clock only a pose has named yet is no HAL's: the first imu of all moves it at once.
  if (imu_named_clock_ && handover_.judge(clock_id_, imu.hdr.clock_id, imu.hdr.stamp_ns) ==
                              msg::ClockHandover::Verdict::kWaiting) {
    ++counters_.imu_other_clock;
    sink.rejected("imu", kImuOtherClock);
    // What the followed clock holds stays held: answered now, without the poses they name, the
    // run would depend on when a stray sample came.
    if (lockstep_) answer_unestimated(imu, sink);
    return false;
  }
  follow_clock(imu.hdr.clock_id, sink);
  imu_named_clock_ = true;
  return true;
}

void EstimatorPipeline::on_imu(const msg::Imu& imu, PipelineSink& sink) {
  if (imu_heard_.repeat(imu.hdr)) {
    // Held, it is answered when its pose comes; run, its answer went out and is said again.
    ++counters_.repeats;
    // A refused imu's repeat has its own answer, whatever the followed clock holds: a new lockstep
    // HAL says its unanswered first step again until it is answered, and would never step.
    if (have_foreign_answer_ && imu.hdr.clock_id == foreign_answer_.hdr.clock_id &&
        imu.hdr.clock_id != clock_id_) {
      sink.state(foreign_answer_);
    } else if (held_count_ == 0 && have_answer_) {
      sink.state(last_answer_);
    }
    return;
  }
  // An imu that fails its own checks names no time base: followed, one malformed sample on a
  // foreign clock would restart the filter in flight, and the next good imu restart it again.
  // It is refused in turn below, like any bad imu.
  if (check_imu(imu, config_.limits) == nullptr && !take_clock_of(imu, sink)) return;
  if (lockstep_ && (held_count_ > 0 || imu.mocap_seq > newest_mocap_seq_)) {
    if (held_count_ == kHoldCapacity) {
      ++counters_.hold_overflows;
      sink.rejected("imu", "lockstep hold full: answered without its mocap_pose");
      process_imu(held_[held_head_], sink);
      held_head_ = (held_head_ + 1) % kHoldCapacity;
      --held_count_;
    }
    held_[(held_head_ + held_count_) % kHoldCapacity] = imu;
    ++held_count_;
    ++counters_.held;
    return;
  }
  process_imu(imu, sink);
}

void EstimatorPipeline::process_imu(const msg::Imu& imu, PipelineSink& sink) {
  const char* reason = check_imu(imu, config_.limits);
  if (reason == nullptr) {
    reason =
        msg::stamp_reason(imu_order_.judge(imu.hdr.stamp_ns), "stamp not after the previous imu");
  }
  if (reason != nullptr) {
    ++counters_.imu_rejected;
    sink.rejected("imu", reason);
    answer(imu, sink);
    return;
  }
  imu_order_.take(imu.hdr.stamp_ns);
  for (const PoseInput& early : poses_before_imu_) {
    if (early.stamp_ns > pose_lead_limit_ns()) {
      refuse_pose(kPoseTooFarAhead, sink);
    } else {
      queue_pose(early, sink);
    }
  }
  poses_before_imu_.clear();
  ImuInput in;
  in.stamp_ns = imu.hdr.stamp_ns;
  in.gyro_frd_rad_s =
      Eigen::Vector3d(imu.gyro_frd_rad_s[0], imu.gyro_frd_rad_s[1], imu.gyro_frd_rad_s[2]);
  in.accel_frd_m_s2 =
      Eigen::Vector3d(imu.accel_frd_m_s2[0], imu.accel_frd_m_s2[1], imu.accel_frd_m_s2[2]);
  filter_.add_imu(in, lockstep_ ? imu.mocap_seq : UINT64_MAX);
  report_stale(sink);
  answer(imu, sink);
}

void EstimatorPipeline::on_mocap(const msg::MocapPose& pose, PipelineSink& sink) {
  if (pose_heard_.repeat(pose.hdr)) {
    ++counters_.repeats;
    return;
  }
  if (have_clock_ && pose.hdr.clock_id != clock_id_) {
    if (has_early_pose_) {
      refuse_pose("clock_id is not the imu's", sink);
    }
    early_pose_ = pose;
    has_early_pose_ = true;
    return;
  }
  follow_clock(pose.hdr.clock_id, sink);  // the first sample of all names the clock
  take_mocap(pose, sink);
}

void EstimatorPipeline::on_local_pose(msg::MocapPose pose, PipelineSink& sink) {
  if (!have_clock_) {
    ++counters_.local_before_imu;
    return;
  }
  pose.hdr.clock_id = clock_id_;
  on_mocap(pose, sink);
}

void EstimatorPipeline::take_mocap(const msg::MocapPose& pose, PipelineSink& sink) {
  // The imu names the pose by seq whatever its content, so a refused pose still counts as
  // arrived; otherwise its imu would wait for ever.
  if (lockstep_ && pose.hdr.seq > newest_mocap_seq_) newest_mocap_seq_ = pose.hdr.seq;
  if (!pose.tracking_valid) {
    // Motive's pose of an untracked body is stale or zero: not an error, not a measurement.
    ++counters_.mocap_not_tracked;
    if (lockstep_) release_held(sink);
    return;
  }
  const char* reason = check_mocap(pose, config_.limits);
  if (reason != nullptr) {
    refuse_pose(reason, sink);
  } else if (!imu_order_.started() || pose.hdr.stamp_ns > pose_lead_limit_ns()) {
    // Before the first imu nothing tells a wrong clock's pose from a good one, and the filter
    // would hold every later pose to it: they wait, in arrival order, to be judged by that imu.
    // So does a pose further ahead of the newest imu than the lead allows: the imu may only be
    // late (a hole, after which the filter starts over from these very poses), and the next imu
    // says which. As many wait as the filter queues (at least one, by its config), and as in its
    // queue the oldest goes first: not a bad pose, only one too many to wait, so not refused.
    if (poses_before_imu_.size() >= config_.filter.pending_poses) {
      poses_before_imu_.erase(poses_before_imu_.begin());
    }
    poses_before_imu_.push_back(pose_input(pose));
  } else {
    queue_pose(pose_input(pose), sink);
  }
  if (lockstep_) release_held(sink);
}

void EstimatorPipeline::refuse_pose(const char* reason, PipelineSink& sink) {
  ++counters_.mocap_rejected;
  sink.rejected("mocap_pose", reason);
}

void EstimatorPipeline::queue_pose(const PoseInput& pose, PipelineSink& sink) {
  if (filter_.add_pose(pose) != PoseVerdict::kQueued) {
    refuse_pose("stamp not after the previous pose", sink);
  }
}

// The filter drops a pose it can no longer place (older than its history, found when an imu is
// added) without a word; to the sender it is a pose refused like any other. One pushed out of its
// full queue by newer ones is no bad pose, as for those that wait for an imu, and is not refused.
void EstimatorPipeline::report_stale(PipelineSink& sink) {
  for (; stale_reported_ < filter_.counters().stale; ++stale_reported_) {
    sink.rejected("mocap_pose", "older than the filter's history");
  }
}

std::uint64_t EstimatorPipeline::pose_lead_limit_ns() const {
  return imu_order_.last_ns() + config_.max_pose_lead_ns;
}

void EstimatorPipeline::release_held(PipelineSink& sink) {
  while (held_count_ > 0 && held_[held_head_].mocap_seq <= newest_mocap_seq_) {
    process_imu(held_[held_head_], sink);
    held_head_ = (held_head_ + 1) % kHoldCapacity;
    --held_count_;
  }
}

// Nothing of the filter, which runs on the other clock, goes into it.
void EstimatorPipeline::answer_unestimated(const msg::Imu& imu, PipelineSink& sink) {
  msg::VehicleState out{};
  out.hdr = msg::answering(imu.hdr, ++state_seq_);
  out.source_id = config_.source_id;
  out.status = msg::ESTIMATE_UNINITIALISED;
  out.attitude_wxyz[0] = 1.0;
  sink.state(out);
  foreign_answer_ = out;
  have_foreign_answer_ = true;
}

void EstimatorPipeline::answer(const msg::Imu& imu, PipelineSink& sink) {
  using namespace block;
  msg::VehicleState out{};
  out.hdr = msg::answering(imu.hdr, ++state_seq_);
  out.source_id = config_.source_id;
  out.status = wire_status(filter_.status());
  out.reset_count = static_cast<std::uint32_t>(filter_.counters().resets);
  const ImuInput& last = filter_.last_imu();
  if (!filter_.initialised()) {
    out.attitude_wxyz[0] = 1.0;
    put3(out.angular_velocity_frd_rad_s, last.gyro_frd_rad_s);
  } else {
    const FilterState& s = filter_.current();
    put3(out.position_ned_m, s.x.position_ned_m);
    put3(out.velocity_ned_m_s, s.x.velocity_ned_m_s);
    Eigen::Quaterniond q = s.x.attitude;
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    out.attitude_wxyz[0] = q.w();
    out.attitude_wxyz[1] = q.x();
    out.attitude_wxyz[2] = q.y();
    out.attitude_wxyz[3] = q.z();
    put3(out.angular_velocity_frd_rad_s, last.gyro_frd_rad_s - s.x.gyro_bias_frd_rad_s);
    put3(out.gyro_bias_frd_rad_s, s.x.gyro_bias_frd_rad_s);
    put3(out.accel_bias_frd_m_s2, s.x.accel_bias_frd_m_s2);
    const auto d = s.P.diagonal();
    put3(out.position_var_m2, d.segment<3>(kPosition));
    put3(out.velocity_var_m2_s2, d.segment<3>(kVelocity));
    put3(out.attitude_var_rad2, d.segment<3>(kAttitude));
  }
  sink.state(out);
  last_answer_ = out;
  have_answer_ = true;

  if (!status_due_ && imu.hdr.stamp_ns >= last_status_ns_ &&
      imu.hdr.stamp_ns - last_status_ns_ < config_.status_period_ns) {
    return;
  }
  status_due_ = false;
  last_status_ns_ = imu.hdr.stamp_ns;
  msg::EstimatorStatus st{};
  st.hdr = msg::answering(imu.hdr, ++status_seq_);
  st.status = out.status;
  const FilterCounters& c = filter_.counters();
  st.fused_count = c.fused;
  st.rejected_count = counters_.mocap_rejected + c.gated + c.stale;
  st.reset_count = c.resets;
  const PoseInnovation& inn = filter_.last_innovation();
  put3(st.position_innovation_m, inn.residual.head<3>());
  put3(st.attitude_innovation_rad, inn.residual.tail<3>());
  st.normalized_innovation_sq = inn.nis;
  st.mocap_age_s = filter_.mocap_age_s();
  sink.status(st);
}

}  // namespace omni::estimator
