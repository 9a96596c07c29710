// omni-estimator: fuses imu and mocap_pose into vehicle_state.
#include "omni/bus/topics.hpp"
#include "omni/estimator/estimator_pipeline.hpp"
#include "omni/runtime/service_main.hpp"

int main(int argc, char** argv) {
  using namespace omni;
  runtime::ServiceMain svc("estimator", "Fuses IMU and mocap poses into vehicle_state");
  if (auto rc = svc.parse(argc, argv)) return *rc;

  estimator::EstimatorPipeline pipeline;
  auto state_pub = svc.node().publish(bus::topics::vehicle_state);
  auto status_pub = svc.node().publish(bus::topics::estimator_status);
  svc.node().subscribe(bus::topics::imu, [&](const msg::Imu& imu) {
    state_pub.write(pipeline.on_imu(imu));
    svc.health().count_loop();
  });
  svc.node().subscribe(bus::topics::mocap_pose,
                       [&](const msg::MocapPose& pose) { pipeline.on_mocap(pose); });
  svc.health().set_state(msg::SERVICE_NOT_IMPLEMENTED, "no filter yet: states are UNINITIALISED");
  return svc.spin();
}
