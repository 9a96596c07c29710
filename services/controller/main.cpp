// omni-controller: flight modes, missions and cascaded control -> wrench_setpoint.
#include "omni/bus/topics.hpp"
#include "omni/controller/controller_pipeline.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/service_main.hpp"

int main(int argc, char** argv) {
  using namespace omni;
  runtime::ServiceMain svc("controller", "Cascaded position/attitude control to a body wrench");
  if (auto rc = svc.parse(argc, argv)) return *rc;

  controller::ControllerPipeline pipeline;
  auto wrench_pub = svc.node().publish(bus::topics::wrench_setpoint);
  auto ack_pub = svc.node().publish(bus::topics::command_ack);
  svc.node().subscribe(bus::topics::vehicle_state, [&](const msg::VehicleState& s) {
    wrench_pub.write(pipeline.on_state(s));
    svc.health().count_loop();
  });
  svc.node().subscribe(bus::topics::command, [&](const msg::Command& cmd) {
    const auto judge = [&](const msg::Command& c, const char*& r) { return pipeline.judge(c, r); };
    if (auto ack = runtime::answer_command(cmd, svc.name(), judge)) ack_pub.write(*ack);
  });
  // Declared inputs the control laws will use.
  svc.node().subscribe(bus::topics::trajectory_setpoint, [](const msg::TrajectorySetpoint&) {});
  svc.node().subscribe(bus::topics::allocator_status, [](const msg::AllocatorStatus&) {});
  svc.node().subscribe(bus::topics::hal_status, [](const msg::HalStatus&) {});
  svc.health().set_state(msg::SERVICE_NOT_IMPLEMENTED, "no control laws yet: wrench is zero");
  return svc.spin();
}
