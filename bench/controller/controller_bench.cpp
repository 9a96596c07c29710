// One control update of omni-controller's library: a vehicle_state in, the
// wrench, reference and status out (Controller::on_state), as the service
// runs it per state at 1 kHz. The goal of the controller issue is <= 5 us.
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <string>

#include "omni/controller/controller.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/msg/schema.hpp"

namespace {

using namespace omni;

const std::string kRoot = OMNI_SOURCE_DIR;

struct Rig {
  explicit Rig(std::uint8_t control_mode)
      : vehicle(model::load_vehicle_file(kRoot + "/deploy/vehicles/x500-gimbal.yaml")),
        config(with_mode(control_mode)),
        ctl(vehicle, config, msg::schema_hash()) {
    spdlog::set_level(spdlog::level::warn);
    hal.ready = hal.link_ok = hal.on_ground = true;
    hal.battery_remaining = 0.9;
    state.status = msg::ESTIMATE_OK;
    state.attitude_wxyz = {1.0, 0.0, 0.0, 0.0};
    state.hdr.clock_id = 1;
    next();
    ctl.on_hal_status(hal);
    command(msg::CMD_ARM, "");
    command(msg::CMD_TAKEOFF, "");
    hal.armed = true;
    hal.on_ground = false;
    ctl.on_hal_status(hal);
    state.position_ned_m[2] = -1.5;
    for (int i = 0; i < 8000; ++i) next();
  }
  static controller::ControllerConfig with_mode(std::uint8_t m) {
    auto c = controller::load_controller_config(kRoot + "/deploy/controllers/x500-gimbal.yaml");
    c.control_mode = m;
    return c;
  }
  void command(std::uint8_t kind, const std::string& text) {
    msg::Command c;
    c.kind = kind;
    c.text.assign(text);
    const char* why = nullptr;
    ctl.judge(c, why);
  }
  // The next state, with a small wobble so every stage has work to do.
  const controller::ControllerOutputs& next() {
    ++k;
    state.hdr.stamp_ns = k * 1'000'000;
    state.hdr.origin_ns = state.hdr.stamp_ns;
    state.hdr.seq = k;
    const double w = 0.01 * std::sin(0.001 * static_cast<double>(k));
    state.position_ned_m[0] = w;
    state.velocity_ned_m_s[1] = w;
    state.angular_velocity_frd_rad_s[0] = w;
    if (k % 100 == 0) ctl.on_hal_status(hal);
    return ctl.on_state(state, nullptr);
  }

  model::VehicleSpec vehicle;
  controller::ControllerConfig config;
  controller::Controller ctl;
  msg::HalStatus hal{};
  msg::VehicleState state{};
  std::uint64_t k = 0;
};

void hold(benchmark::State& s, std::uint8_t mode) {
  Rig rig(mode);
  for (auto _ : s) benchmark::DoNotOptimize(rig.next().wrench);
  s.counters["mode_hold"] = rig.ctl.flight_mode() == msg::FLIGHT_HOLD ? 1.0 : 0.0;
}

void BM_UpdateHoldOmni(benchmark::State& s) {
  hold(s, msg::CONTROL_MODE_OMNI);
}
void BM_UpdateHoldConventional(benchmark::State& s) {
  hold(s, msg::CONTROL_MODE_CONVENTIONAL);
}

void BM_UpdateMissionOmni(benchmark::State& s) {
  Rig rig(msg::CONTROL_MODE_OMNI);
  const std::string square = kRoot + "/deploy/missions/square.yaml";
  rig.command(msg::CMD_MISSION, square);
  std::int64_t in_mission = 0, n = 0;
  for (auto _ : s) {
    benchmark::DoNotOptimize(rig.next().wrench);
    ++n;
    if (rig.ctl.flight_mode() == msg::FLIGHT_MISSION) {
      ++in_mission;
    } else {
      s.PauseTiming();
      rig.command(msg::CMD_MISSION, square);
      s.ResumeTiming();
    }
  }
  s.counters["in_mission"] = static_cast<double>(in_mission) / static_cast<double>(n);
}

BENCHMARK(BM_UpdateHoldOmni);
BENCHMARK(BM_UpdateHoldConventional);
BENCHMARK(BM_UpdateMissionOmni);

}  // namespace

BENCHMARK_MAIN();
