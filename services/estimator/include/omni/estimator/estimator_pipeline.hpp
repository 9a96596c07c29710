#ifndef OMNI_ESTIMATOR_ESTIMATOR_PIPELINE_HPP
#define OMNI_ESTIMATOR_ESTIMATOR_PIPELINE_HPP

#include <cstdint>

#include "omni/msg/imu.hpp"
#include "omni/msg/mocap_pose.hpp"
#include "omni/msg/vehicle_state.hpp"

namespace omni::estimator {

// The estimator's place in the pipeline before its filter exists: one
// vehicle_state per imu sample (DESIGN.md §5 rule 1), flagged
// UNINITIALISED, so the graph steps and nothing downstream mistakes it for
// an estimate.
class EstimatorPipeline {
 public:
  msg::VehicleState on_imu(const msg::Imu& imu);
  void on_mocap(const msg::MocapPose& pose);
  std::uint64_t mocap_seen() const { return mocap_seen_; }

 private:
  std::uint64_t seq_ = 0;
  std::uint64_t mocap_seen_ = 0;
};

}  // namespace omni::estimator

#endif
