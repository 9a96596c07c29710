#include "omni/estimator/estimator_pipeline.hpp"

namespace omni::estimator {

msg::VehicleState EstimatorPipeline::on_imu(const msg::Imu& imu) {
  msg::VehicleState state;
  state.hdr.stamp_ns = imu.hdr.stamp_ns;
  state.hdr.origin_ns = imu.hdr.origin_ns;
  state.hdr.clock_id = imu.hdr.clock_id;
  state.hdr.seq = ++seq_;
  state.attitude_wxyz = {1.0, 0.0, 0.0, 0.0};
  state.status = msg::ESTIMATE_UNINITIALISED;
  return state;
}

void EstimatorPipeline::on_mocap(const msg::MocapPose& /*pose*/) {
  ++mocap_seen_;
}

}  // namespace omni::estimator
