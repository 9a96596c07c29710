// omni-allocator: wrench_setpoint -> rotor thrusts and tilts.
#include <spdlog/spdlog.h>

#include "omni/allocator/allocator_pipeline.hpp"
#include "omni/bus/topics.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/service_main.hpp"

int main(int argc, char** argv) {
  using namespace omni;
  runtime::ServiceMain svc("allocator", "Turns the body wrench into rotor thrusts and tilt angles");
  const std::string& vehicle_file = svc.add_vehicle_flag();
  if (auto rc = svc.parse(argc, argv)) return *rc;

  const auto loaded_vehicle = svc.load([&] { return model::load_vehicle_file(vehicle_file); });
  if (!loaded_vehicle) return runtime::ServiceMain::kBadConfig;
  const model::VehicleSpec& vehicle = *loaded_vehicle;
  allocator::AllocatorPipeline pipeline(vehicle);
  auto cmd_pub = svc.node().publish(bus::topics::actuator_command);
  auto status_pub = svc.node().publish(bus::topics::allocator_status);
  auto ack_pub = svc.node().publish(bus::topics::command_ack);
  svc.node().subscribe(bus::topics::wrench_setpoint, [&](const msg::WrenchSetpoint& w) {
    const auto& out = pipeline.on_wrench(w);
    cmd_pub.write(out.command);
    status_pub.write(out.status);
    svc.health().count_loop();
  });
  svc.node().subscribe(bus::topics::command, [&](const msg::Command& cmd) {
    if (cmd.kind != msg::CMD_SET_ALLOCATOR || !runtime::addressed_to(cmd, svc.name())) return;
    ack_pub.write(
        runtime::make_ack(cmd, svc.name(), msg::ACK_REJECTED, "no allocators are implemented yet"));
  });
  svc.health().set_state(
      msg::SERVICE_NOT_IMPLEMENTED,
      "no allocator yet: motors safe, " + std::to_string(vehicle.rotors.size()) + " rotors");
  return svc.spin();
}
