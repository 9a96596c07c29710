// One whole step of the simulated HAL in-process, as lockstep runs it: sensors sampled and
// packed into messages, the answering command through the gate, one physics step. Its
// reciprocal is the fastest a lockstep flight can go with the pipeline answering instantly.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

#include "omni/hal_sim/sim_driver.hpp"
#include "omni/hal_sim/sim_hal.hpp"
#include "omni/model/vehicle.hpp"

namespace {

using namespace omni;

struct Nothing : hal_sim::SimDriver::Sink {
  const hal_sim::SimHal::Outputs* last = nullptr;
  void publish(const hal_sim::SimHal::Outputs& out) override { last = &out; }
  void repeat(const hal_sim::SimHal::Outputs&) override {}
};

void BM_SimHalLockstepStep(benchmark::State& state) {
  const model::VehicleSpec v =
      model::load_vehicle_file(std::string(OMNI_SOURCE_DIR) + "/deploy/vehicles/x500-gimbal.yaml");
  hal_sim::SimHalOptions o;
  o.lockstep = true;
  o.scenario.gusts = {0.3, 1.0};
  hal_sim::SimHal hal(v, o);
  Nothing sink;
  hal_sim::SimDriver::Options d;
  d.lockstep = true;
  hal_sim::SimDriver driver(hal, sink, d);
  const auto now = hal_sim::SimDriver::WallClock::now();
  driver.start(now);
  msg::Command arm;
  arm.kind = msg::CMD_ARM;
  std::string reason;
  hal.on_command(arm, reason);
  msg::ActuatorCommand c;
  c.rotor_count = 4;
  c.armed = true;
  c.hdr.clock_id = hal.clock_id();
  const auto step = [&] {
    c.hdr.origin_ns = sink.last->imu.hdr.stamp_ns;
    c.hdr.stamp_ns = c.hdr.origin_ns;
    // Hold 2 m up on the truth, so the timed steps are airborne ones (a resting vehicle skips
    // the integration).
    const auto& s = hal.core().state();
    const double up = -2.0 - s.position_ned_m.z();
    const double thrust = v.hover_thrust_n() * (1.0 - 0.5 * up + 0.6 * s.velocity_ned_m_s.z());
    for (std::size_t i = 0; i < 4; ++i) c.thrust_n[i] = std::clamp(thrust, 0.0, 12.0);
    return driver.on_actuator_command(c, now) == hal_sim::ActuatorCommandGate::Verdict::kAccepted;
  };
  for (int k = 0; k < 3000; ++k) step();  // take off first
  for (auto _ : state) {
    if (!step()) {
      state.SkipWithError(hal.gate().last_reason().c_str());
      break;
    }
  }
  if (hal.core().ground().on_ground) state.SkipWithError("it did not fly: the timing is cheap");
  state.counters["realtime_factor"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * hal.core().dt_s(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimHalLockstepStep)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
