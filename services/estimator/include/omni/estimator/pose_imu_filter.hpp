#ifndef OMNI_ESTIMATOR_POSE_IMU_FILTER_HPP
#define OMNI_ESTIMATOR_POSE_IMU_FILTER_HPP

// The estimator's fusion logic on plain values: the error-state EKF plus what makes it usable
// on a real stream.
//
// - Latency compensation: every IMU step's state and covariance is kept in a ring. A pose
//   stamped in the past is fused at its own stamp (the step that holds it is split at that
//   instant), and the steps after it are re-propagated from the stored IMU samples.
// - Poses wait in a FIFO until the IMU has reached their stamp; a caller in lockstep also caps
//   which poses may be fused by seq, so the result never depends on arrival order.
// - Innovation gating (NIS), counting, and a re-anchor when a jump persists. That re-anchor
//   takes its velocity from the run of agreeing poses it was gated on: a coasted velocity gone
//   wrong (a long outage) would otherwise gate every later pose, re-anchor after re-anchor.
// - Initialisation from a few agreeing poses; OK / DEGRADED / LOST from the data time since the
//   last fused pose. After LOST the returning poses re-anchor as a gated run does, velocity from
//   their motion (the coasted estimate is not trusted); until then the estimate stays LOST.
//
// Stamps are integers in ns of one clock; the caller (EstimatorPipeline) has checked inputs
// for finiteness, ranges and monotonicity. Nothing here allocates after construction.
//
// Limits: poses must come in stamp order (a pose older than the last one fused is refused, since
// the history after it already holds that fusion); a pose older than the history is dropped as
// stale; the IMU sample is taken as point-sampled at its stamp, integrated as the mean of the
// step's two end samples.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omni/estimator/error_state_ekf.hpp"
#include "omni/estimator/filter_config.hpp"

namespace omni::estimator {

struct ImuInput {
  std::uint64_t stamp_ns = 0;
  Eigen::Vector3d gyro_frd_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_frd_m_s2 = Eigen::Vector3d::Zero();
};

// The internal pose type every mocap source delivers (topic, NatNet, ROS 2).
struct PoseInput {
  std::uint64_t stamp_ns = 0;  // camera mid-exposure
  std::uint64_t seq = 0;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FRD -> world NED
};

enum class EstimateStatus : std::uint8_t { kUninitialised, kOk, kDegraded, kLost };

enum class PoseVerdict : std::uint8_t {
  kQueued,
  kNotMonotonic,  // not newer than the last pose queued or fused
};

struct FilterCounters {
  std::uint64_t fused = 0;
  std::uint64_t gated = 0;       // rejected by the innovation gate
  std::uint64_t stale = 0;       // older than the history: too late to place
  std::uint64_t overflowed = 0;  // pushed out of a full queue by a newer one: not a bad pose
  std::uint64_t not_monotonic = 0;
  std::uint64_t resets = 0;  // initialisations and re-anchors
  std::uint64_t imu_gaps = 0;
};

class PoseImuFilter {
 public:
  explicit PoseImuFilter(const FilterConfig& config);  // throws std::invalid_argument

  // Forgets everything but the counters: UNINITIALISED until poses arrive again.
  void restart();

  PoseVerdict add_pose(const PoseInput& pose);
  // Advances to imu.stamp_ns (which must be later than the last one), then fuses the queued
  // poses stamped at or before it whose seq is at most max_pose_seq.
  void add_imu(const ImuInput& imu, std::uint64_t max_pose_seq = UINT64_MAX);

  EstimateStatus status() const { return status_; }
  bool initialised() const { return initialised_; }
  // The estimate at the last IMU stamp (meaningful once initialised).
  const FilterState& current() const;
  std::uint64_t stamp_ns() const { return last_imu_.stamp_ns; }
  const ImuInput& last_imu() const { return last_imu_; }
  // Data time since the last fused pose's stamp; negative when none was fused yet.
  double mocap_age_s() const;
  const PoseInnovation& last_innovation() const { return last_innovation_; }
  const FilterCounters& counters() const { return counters_; }
  std::size_t history_size() const { return history_count_; }
  std::size_t pending_size() const { return pending_count_; }
  const FilterConfig& config() const { return config_; }

 private:
  struct Entry {
    std::uint64_t stamp_ns = 0;
    Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
    Eigen::Vector3d accel = Eigen::Vector3d::Zero();
    FilterState state;
  };

  Entry& entry(std::size_t i);  // 0 = oldest
  const Entry& entry(std::size_t i) const;
  void push_entry(const ImuInput& imu, const FilterState& state);
  void clear_history();
  const PoseInput& pending(std::size_t i) const;
  void pop_pending();
  void try_initialise(const ImuInput& imu, std::uint64_t max_pose_seq);
  void fuse_ready(std::uint64_t max_pose_seq);
  void fuse_one(FilterState& s, const PoseInput& pose);
  // A pose gated, or back after an outage: one more of a run that re-anchors once long enough.
  void extend_run(FilterState& s, const PoseInput& pose, bool after_outage);
  // `run_from`: the first pose of the run that forced it, whose motion to `pose` gives the
  // velocity; a run too short to say keeps the velocity.
  void anchor(FilterState& s, const PoseInput& pose, const PoseInput* run_from);
  FilterState initial_state(const PoseInput& pose) const;
  void update_status();

  FilterConfig config_;
  std::vector<Entry> history_;  // ring, preallocated
  std::size_t history_head_ = 0;
  std::size_t history_count_ = 0;
  std::vector<PoseInput> pending_;  // ring, preallocated
  std::size_t pending_head_ = 0;
  std::size_t pending_count_ = 0;

  bool initialised_ = false;
  bool have_imu_ = false;
  ImuInput last_imu_;
  EstimateStatus status_ = EstimateStatus::kUninitialised;
  std::uint64_t last_pose_stamp_ns_ = 0;  // newest queued or fused (monotonicity)
  bool have_pose_ = false;
  std::uint64_t last_fused_stamp_ns_ = 0;
  bool have_fused_ = false;
  std::uint32_t init_agreeing_ = 0;
  PoseInput init_last_;
  std::uint32_t rejected_in_row_ = 0;
  PoseInput rejected_first_;
  PoseInput rejected_last_;
  PoseInnovation last_innovation_;
  FilterCounters counters_;
  FilterState scratch_;
  // The state just after the newest fused pose, at its stamp. A later pose inside the same IMU
  // step replays from here: the step's stored start does not hold that fusion (only the step's
  // end does), and replaying from it would undo it.
  bool have_after_fusion_ = false;
  std::uint64_t after_fusion_ns_ = 0;
  FilterState after_fusion_;
};

}  // namespace omni::estimator

#endif  // OMNI_ESTIMATOR_POSE_IMU_FILTER_HPP
