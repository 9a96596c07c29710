#include "omni/estimator/estimator_pipeline.hpp"

#include "omni/msg/stamp_rules.hpp"

namespace omni::estimator {

msg::VehicleState EstimatorPipeline::on_imu(const msg::Imu& imu) {
  msg::VehicleState state;
  state.hdr = msg::answering(imu.hdr, ++seq_);
  state.attitude_wxyz = {1.0, 0.0, 0.0, 0.0};
  state.status = msg::ESTIMATE_UNINITIALISED;
  return state;
}

void EstimatorPipeline::on_mocap(const msg::MocapPose& /*pose*/) {
  ++mocap_seen_;
}

}  // namespace omni::estimator
