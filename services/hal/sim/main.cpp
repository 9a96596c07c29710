// omni-hal-sim: the simulated vehicle at the bottom of the graph.
#include "omni/bus/topics.hpp"
#include "omni/hal_sim/hal_sim_status.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/monotonic_clock.hpp"
#include "omni/runtime/service_main.hpp"

int main(int argc, char** argv) {
  using namespace omni;
  runtime::ServiceMain svc("hal-sim", "Simulated vehicle: physics, actuators and sensors");
  const std::string& vehicle_file = svc.add_vehicle_flag();
  if (auto rc = svc.parse(argc, argv)) return *rc;

  const auto loaded_vehicle = svc.load([&] { return model::load_vehicle_file(vehicle_file); });
  if (!loaded_vehicle) return runtime::ServiceMain::kBadConfig;
  const model::VehicleSpec& vehicle = *loaded_vehicle;
  hal_sim::HalSimStatus hal(vehicle);
  auto& node = svc.node();
  // The outputs of the contract, declared now so the graph's shape is final.
  auto imu_pub = node.publish(bus::topics::imu);
  auto mocap_pub = node.publish(bus::topics::mocap_pose);
  auto feedback_pub = node.publish(bus::topics::actuator_feedback);
  auto truth_pub = node.publish(bus::topics::ground_truth);
  auto clock_pub = node.publish(bus::topics::clock);
  auto status_pub = node.publish(bus::topics::hal_status);
  auto ack_pub = node.publish(bus::topics::command_ack);
  node.subscribe(bus::topics::actuator_command,
                 [&](const msg::ActuatorCommand&) { svc.health().count_loop(); });
  node.subscribe(bus::topics::command, [&](const msg::Command& cmd) {
    const auto judge = [&](const msg::Command& c, const char*& r) { return hal.judge(c, r); };
    if (auto ack = runtime::answer_command(cmd, svc.name(), judge)) ack_pub.write(*ack);
  });
  node.executor().add_timer(std::chrono::milliseconds(100),
                            [&] { status_pub.write(hal.status(runtime::monotonic_ns())); });
  status_pub.write(hal.status(runtime::monotonic_ns()));
  svc.health().set_state(msg::SERVICE_NOT_IMPLEMENTED, "no physics yet: not ready to arm");
  return svc.spin();
}
