#include "omni/estimator/pose_imu_filter.hpp"

#include <numbers>
#include <stdexcept>

#include "omni/estimator/rotation.hpp"

namespace omni::estimator {
namespace {

// Over a run this long, pose noise costs the velocity a few cm/s even at 360 Hz (twelve poses span
// 31 ms); a run of two or three poses (a small reset_after_rejections) would not do.
constexpr double kMinRunForVelocity_s = 0.02;

double seconds_between(std::uint64_t from_ns, std::uint64_t to_ns) {
  return to_ns >= from_ns ? static_cast<double>(to_ns - from_ns) * 1e-9
                          : -static_cast<double>(from_ns - to_ns) * 1e-9;
}

bool poses_agree(const PoseInput& a, const PoseInput& b, double max_m, double max_rad) {
  if ((a.position_ned_m - b.position_ned_m).norm() > max_m) return false;
  return a.attitude.angularDistance(b.attitude) <= max_rad;
}

}  // namespace

PoseImuFilter::PoseImuFilter(const FilterConfig& config) : config_(config) {
  if (const std::string problem = validate(config); !problem.empty()) {
    throw std::invalid_argument(problem);
  }
  history_.resize(config_.history_length);
  pending_.resize(config_.pending_poses);
}

void PoseImuFilter::restart() {
  initialised_ = false;
  have_imu_ = false;
  clear_history();
  pending_head_ = 0;
  pending_count_ = 0;
  have_pose_ = false;
  have_fused_ = false;
  init_agreeing_ = 0;
  rejected_in_row_ = 0;
  status_ = EstimateStatus::kUninitialised;
}

PoseImuFilter::Entry& PoseImuFilter::entry(std::size_t i) {
  return history_[(history_head_ + i) % history_.size()];
}

const PoseImuFilter::Entry& PoseImuFilter::entry(std::size_t i) const {
  return history_[(history_head_ + i) % history_.size()];
}

void PoseImuFilter::push_entry(const ImuInput& imu, const FilterState& state) {
  if (history_count_ == history_.size()) {
    history_head_ = (history_head_ + 1) % history_.size();
    --history_count_;
  }
  Entry& e = entry(history_count_);
  ++history_count_;
  e.stamp_ns = imu.stamp_ns;
  e.gyro = imu.gyro_frd_rad_s;
  e.accel = imu.accel_frd_m_s2;
  e.state = state;
}

void PoseImuFilter::clear_history() {
  history_head_ = 0;
  history_count_ = 0;
  have_after_fusion_ = false;
}

const PoseInput& PoseImuFilter::pending(std::size_t i) const {
  return pending_[(pending_head_ + i) % pending_.size()];
}

void PoseImuFilter::pop_pending() {
  pending_head_ = (pending_head_ + 1) % pending_.size();
  --pending_count_;
}

const FilterState& PoseImuFilter::current() const {
  return history_count_ > 0 ? entry(history_count_ - 1).state : scratch_;
}

double PoseImuFilter::mocap_age_s() const {
  return have_fused_ ? seconds_between(last_fused_stamp_ns_, last_imu_.stamp_ns) : -1.0;
}

PoseVerdict PoseImuFilter::add_pose(const PoseInput& pose) {
  if (have_pose_ && pose.stamp_ns <= last_pose_stamp_ns_) {
    ++counters_.not_monotonic;
    return PoseVerdict::kNotMonotonic;
  }
  have_pose_ = true;
  last_pose_stamp_ns_ = pose.stamp_ns;
  if (pending_count_ == pending_.size()) {
    pop_pending();
    ++counters_.overflowed;
  }
  pending_[(pending_head_ + pending_count_) % pending_.size()] = pose;
  ++pending_count_;
  return PoseVerdict::kQueued;
}

void PoseImuFilter::add_imu(const ImuInput& imu, std::uint64_t max_pose_seq) {
  if (initialised_) {
    const double dt = seconds_between(last_imu_.stamp_ns, imu.stamp_ns);
    if (dt > config_.max_imu_gap_s) {
      ++counters_.imu_gaps;
      initialised_ = false;
      have_fused_ = false;
      clear_history();
    } else {
      scratch_ = entry(history_count_ - 1).state;
      propagate(scratch_, 0.5 * (last_imu_.gyro_frd_rad_s + imu.gyro_frd_rad_s),
                0.5 * (last_imu_.accel_frd_m_s2 + imu.accel_frd_m_s2), dt, config_.imu);
      push_entry(imu, scratch_);
      last_imu_ = imu;
      fuse_ready(max_pose_seq);
      update_status();
      return;
    }
  }
  last_imu_ = imu;
  have_imu_ = true;
  try_initialise(imu, max_pose_seq);
  update_status();
}

void PoseImuFilter::try_initialise(const ImuInput& imu, std::uint64_t max_pose_seq) {
  while (pending_count_ > 0 && pending(0).stamp_ns <= imu.stamp_ns &&
         pending(0).seq <= max_pose_seq) {
    const PoseInput pose = pending(0);
    pop_pending();
    const bool agrees =
        init_agreeing_ > 0 &&
        poses_agree(pose, init_last_, config_.init_agreement_m, config_.init_agreement_rad);
    init_agreeing_ = agrees ? init_agreeing_ + 1 : 1;
    init_last_ = pose;
    if (init_agreeing_ < config_.init_poses) continue;
    // Newer poses of the same body already here (after a hole in the imu stream, as long as it
    // was): start from the newest of them, not from one that old.
    if (pending_count_ > 0 && pending(0).stamp_ns <= imu.stamp_ns &&
        pending(0).seq <= max_pose_seq &&
        poses_agree(pending(0), pose, config_.init_agreement_m, config_.init_agreement_rad)) {
      continue;
    }

    // The pose is a latency old; anchoring it at the IMU's stamp costs that much motion once,
    // which the next fused poses take out.
    clear_history();
    push_entry(imu, initial_state(pose));
    initialised_ = true;
    ++counters_.resets;
    have_fused_ = true;
    last_fused_stamp_ns_ = pose.stamp_ns;
    init_agreeing_ = 0;
    rejected_in_row_ = 0;
    fuse_ready(max_pose_seq);
    return;
  }
}

void PoseImuFilter::fuse_ready(std::uint64_t max_pose_seq) {
  const std::uint64_t newest_ns = entry(history_count_ - 1).stamp_ns;
  std::size_t n = 0;
  while (n < pending_count_ && pending(n).stamp_ns <= newest_ns && pending(n).seq <= max_pose_seq) {
    ++n;
  }
  while (n > 0 && pending(0).stamp_ns < entry(0).stamp_ns) {
    pop_pending();
    ++counters_.stale;
    --n;
  }
  if (n == 0) return;

  // Rewind to the last stored step at or before the oldest pose, then replay every later step
  // from its stored IMU samples, splitting a step where a pose falls inside it.
  std::size_t i = history_count_ - 1;
  while (entry(i).stamp_ns > pending(0).stamp_ns) --i;
  FilterState& s = scratch_;
  std::uint64_t t_ns = entry(i).stamp_ns;
  std::size_t k = 0;
  const auto fuse_next = [&] {
    fuse_one(s, pending(k++));
    if (k == n) {
      after_fusion_ = s;
      after_fusion_ns_ = t_ns;
      have_after_fusion_ = true;
    }
  };
  if (have_after_fusion_ && after_fusion_ns_ > t_ns && after_fusion_ns_ < pending(0).stamp_ns) {
    s = after_fusion_;  // a pose fused earlier inside this step: go on from just after it
    t_ns = after_fusion_ns_;
  } else {
    s = entry(i).state;
    while (k < n && pending(k).stamp_ns == t_ns) fuse_next();
    entry(i).state = s;
  }
  for (std::size_t j = i + 1; j < history_count_; ++j) {
    Entry& before = entry(j - 1);
    Entry& after = entry(j);
    const Eigen::Vector3d gyro = 0.5 * (before.gyro + after.gyro);
    const Eigen::Vector3d accel = 0.5 * (before.accel + after.accel);
    while (k < n && pending(k).stamp_ns <= after.stamp_ns) {
      propagate(s, gyro, accel, seconds_between(t_ns, pending(k).stamp_ns), config_.imu);
      t_ns = pending(k).stamp_ns;
      fuse_next();
    }
    propagate(s, gyro, accel, seconds_between(t_ns, after.stamp_ns), config_.imu);
    t_ns = after.stamp_ns;
    after.state = s;
  }
  for (std::size_t m = 0; m < n; ++m) pop_pending();
}

void PoseImuFilter::fuse_one(FilterState& s, const PoseInput& pose) {
  // Back after an outage, the coasted velocity is dead reckoning's drift (metres a second after a
  // minute): anchored on the first pose back it read OK at once, and the controller flew on it.
  // The returning poses are a run as a persistent jump's are, and the estimate stays LOST until
  // their motion gives the velocity.
  // By the IMU's time, as the status is judged: a first pose back stamped a latency short of the
  // limit, after the status said LOST, went through the gate and read OK on the drift's velocity.
  if (mocap_age_s() > config_.lost_after_s ||
      seconds_between(last_fused_stamp_ns_, pose.stamp_ns) > config_.lost_after_s) {
    extend_run(s, pose, /*after_outage=*/true);
    return;
  }
  const PoseInnovation innovation =
      pose_innovation(s, pose.position_ned_m, pose.attitude, config_.mocap);
  last_innovation_ = innovation;
  if (innovation.nis > config_.gate_nis) {
    ++counters_.gated;
    extend_run(s, pose, /*after_outage=*/false);
    return;
  }
  apply_pose(s, innovation, config_.mocap);
  ++counters_.fused;
  last_fused_stamp_ns_ = pose.stamp_ns;
  rejected_in_row_ = 0;
}

void PoseImuFilter::extend_run(FilterState& s, const PoseInput& pose, bool after_outage) {
  // One run is poses that agree with the motion the run itself shows, none an outage apart (a run
  // begun before an outage is not continued by the poses after it). An absolute 5 cm between poses
  // was a vehicle at rest: one back from an outage at 6 m/s (120 Hz), or 1.5 m/s (30 Hz), never
  // made a run and stayed LOST. The second pose may be any motion a vehicle makes, and the
  // prediction is allowed what an acceleration does to a chord (a turn at 30 Hz). The attitude
  // must turn no faster than a vehicle does: the anchor takes the last pose's attitude unjudged,
  // and a flipped one at the right place would otherwise read OK.
  constexpr double kMaxRunSpeed_m_s = 20.0;
  constexpr double kMaxRunAccel_m_s2 = 20.0;
  constexpr double kMaxRunRate_rad_s = 2.0 * std::numbers::pi;
  bool agrees = false;
  if (rejected_in_row_ > 0) {
    const double dt = seconds_between(rejected_last_.stamp_ns, pose.stamp_ns);
    const double span = seconds_between(rejected_first_.stamp_ns, rejected_last_.stamp_ns);
    Eigen::Vector3d predicted = rejected_last_.position_ned_m;
    double within = config_.reset_agreement_m;
    if (rejected_in_row_ >= 2 && span > 0.0) {
      predicted += (rejected_last_.position_ned_m - rejected_first_.position_ned_m) / span * dt;
      within += 0.5 * kMaxRunAccel_m_s2 * dt * (span + dt);
    } else {
      within += kMaxRunSpeed_m_s * dt;
    }
    agrees = dt <= config_.lost_after_s && (pose.position_ned_m - predicted).norm() <= within &&
             pose.attitude.angularDistance(rejected_last_.attitude) <=
                 config_.init_agreement_rad + kMaxRunRate_rad_s * dt;
  }
  rejected_in_row_ = agrees ? rejected_in_row_ + 1 : 1;
  if (rejected_in_row_ == 1) rejected_first_ = pose;
  rejected_last_ = pose;
  // Back from an outage the run must also be long enough in time to say the velocity, which
  // nothing else does then (over 550 Hz twelve poses span less).
  const bool long_enough = !after_outage || seconds_between(rejected_first_.stamp_ns,
                                                            pose.stamp_ns) >= kMinRunForVelocity_s;
  if (rejected_in_row_ >= config_.reset_after_rejections && long_enough) {
    anchor(s, pose, &rejected_first_);
  }
}

void PoseImuFilter::anchor(FilterState& s, const PoseInput& pose, const PoseInput* run_from) {
  using namespace block;
  // Velocity and biases stay (they were not what jumped); their trust, and every correlation
  // with the old position and attitude, goes. After a gated run the poses themselves say how
  // fast the vehicle goes: the coasted velocity may be what gated them.
  const FilterState fresh = initial_state(pose);
  s.x.position_ned_m = pose.position_ned_m;
  s.x.attitude = pose.attitude.normalized();
  const double run_s = run_from ? seconds_between(run_from->stamp_ns, pose.stamp_ns) : 0.0;
  if (run_s >= kMinRunForVelocity_s) {
    s.x.velocity_ned_m_s = (pose.position_ned_m - run_from->position_ned_m) / run_s;
  }
  const Eigen::Matrix<double, 6, 6> biases = s.P.bottomRightCorner<6, 6>();
  s.P = fresh.P;
  s.P.bottomRightCorner<6, 6>() = biases;
  ++counters_.resets;
  last_fused_stamp_ns_ = pose.stamp_ns;
  rejected_in_row_ = 0;
}

FilterState PoseImuFilter::initial_state(const PoseInput& pose) const {
  using namespace block;
  FilterState s;
  s.x.position_ned_m = pose.position_ned_m;
  s.x.attitude = pose.attitude.normalized();
  const InitialSigmas& sig = config_.initial;
  s.P.setZero();
  auto d = s.P.diagonal();
  d.segment<3>(kPosition).setConstant(sig.position_m * sig.position_m);
  d.segment<3>(kVelocity).setConstant(sig.velocity_m_s * sig.velocity_m_s);
  d.segment<3>(kAttitude).setConstant(sig.attitude_rad * sig.attitude_rad);
  d.segment<3>(kGyroBias).setConstant(sig.gyro_bias_rad_s * sig.gyro_bias_rad_s);
  d.segment<3>(kAccelBias).setConstant(sig.accel_bias_m_s2 * sig.accel_bias_m_s2);
  return s;
}

void PoseImuFilter::update_status() {
  if (!initialised_) {
    status_ = EstimateStatus::kUninitialised;
    return;
  }
  const double age = mocap_age_s();
  if (age > config_.lost_after_s) {
    status_ = EstimateStatus::kLost;
  } else if (age > config_.degraded_after_s) {
    status_ = EstimateStatus::kDegraded;
  } else {
    status_ = EstimateStatus::kOk;
  }
}

}  // namespace omni::estimator
