// omni-hal-sim: the simulated vehicle at the bottom of the graph.
#include <spdlog/spdlog.h>

#include <chrono>
#include <functional>

#include "omni/bus/topics.hpp"
#include "omni/hal_sim/imu_publications.hpp"
#include "omni/hal_sim/scenario.hpp"
#include "omni/hal_sim/sim_driver.hpp"
#include "omni/hal_sim/sim_hal.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/msg/repeat_filter.hpp"
#include "omni/runtime/clock_id.hpp"
#include "omni/runtime/command_intake.hpp"
#include "omni/runtime/logging.hpp"
#include "omni/runtime/monotonic_clock.hpp"
#include "omni/runtime/service_main.hpp"
#include "omni/runtime/stall_report.hpp"

namespace {

using namespace omni;

struct BusSink : hal_sim::SimDriver::Sink {
  bus::Publisher<msg::Imu> imu;
  bus::Publisher<msg::MocapPose> mocap;
  bus::Publisher<msg::ActuatorFeedback> feedback;
  bus::Publisher<msg::GroundTruth> truth;
  bus::Publisher<msg::SimClock> clock;
  // hal_status on sim time as well as wall time (SimHal::Outputs::status_due).
  std::function<void()> every_tenth_s;
  hal_sim::ImuPublications imu_sent;

  explicit BusSink(bus::Node& node)
      : imu(node.publish(bus::topics::imu)),
        mocap(node.publish(bus::topics::mocap_pose)),
        feedback(node.publish(bus::topics::actuator_feedback)),
        truth(node.publish(bus::topics::ground_truth)),
        clock(node.publish(bus::topics::clock)) {}

  void publish(const hal_sim::SimHal::Outputs& out) override {
    // Status before the step's sensors: a consumer then sees it before anything computed
    // from them, in every run alike.
    if (every_tenth_s && out.status_due) every_tenth_s();
    // Mocap first: lockstep consumers wait for the pose the imu names, and the earlier it is
    // on the wire the shorter that wait.
    for (std::uint32_t i = 0; i < out.mocap_count; ++i) mocap.write(out.mocap[i]);
    if (out.imu_due) {
      imu_sent.record(out.imu.hdr.stamp_ns, runtime::monotonic_ns());
      imu.write(out.imu);
      feedback.write(out.feedback);
    }
    truth.write(out.truth);
    clock.write(out.clock);
  }
  void repeat(const hal_sim::SimHal::Outputs& out) override {
    for (std::uint32_t i = 0; i < out.mocap_count; ++i) mocap.write(out.mocap[i]);
    if (out.imu_due) imu.write(out.imu);
  }
};

}  // namespace

int main(int argc, char** argv) {
  runtime::ServiceMain svc("hal-sim", "Simulated vehicle: physics, actuators and sensors");
  const std::string& vehicle_file = svc.add_vehicle_flag();
  bool lockstep = false;
  std::string scenario_file;
  std::uint64_t seed = 1;
  double step_timeout_ms = 200.0;
  std::uint32_t fallback_after = 5;
  double command_timeout_ms = 50.0;
  double run_until_s = -1.0;
  auto* mode = svc.app().add_option_group("stepping", "How the simulation steps (DESIGN.md §5)");
  mode->add_flag("--lockstep", lockstep,
                 "Wait for each step's actuator_command (needs --qos-profile lockstep)");
  mode->add_flag("--realtime{false}", lockstep, "Step on the wall clock (the default)");
  svc.app()
      .add_option("--scenario", scenario_file, "Scenario file: disturbances, sensors, start")
      ->check(CLI::ExistingFile);
  svc.app().add_option("--seed", seed, "Seed of every random process")->capture_default_str();
  svc.app()
      .add_option("--step-timeout-ms", step_timeout_ms, "Lockstep: wait this long for a command")
      ->check(omni::runtime::finite_range(1.0, 60000.0))
      ->capture_default_str();
  svc.app()
      .add_option("--fallback-after", fallback_after,
                  "Lockstep: steps in a row missed or answered with a refused command before the "
                  "fallback landing")
      ->check(CLI::Range(1u, 100000u))
      ->capture_default_str();
  svc.app()
      .add_option("--command-timeout-ms", command_timeout_ms,
                  "Real time: commands older than this start the fallback landing")
      ->check(omni::runtime::finite_range(1.0, 10000.0))
      ->capture_default_str();
  svc.app()
      .add_option("--run-until", run_until_s,
                  "Lockstep: pause at this sim time, s, until a CMD_SIM_RUN_UNTIL moves it on")
      ->check(omni::runtime::finite_range(0.0, 1e6));
  if (auto rc = svc.parse(argc, argv)) return *rc;

  if (lockstep && svc.node_options().profile != bus::QosProfile::kLockstep) {
    spdlog::error(
        "--lockstep needs --qos-profile lockstep (or OMNI_QOS_PROFILE=lockstep) on "
        "every service: a best-effort stream may drop the step being waited for");
    return runtime::ServiceMain::kBadConfig;
  }
  const auto vehicle = svc.load([&] { return model::load_vehicle_file(vehicle_file); });
  if (!vehicle) return runtime::ServiceMain::kBadConfig;
  const auto scenario = svc.load([&] {
    return scenario_file.empty() ? hal_sim::Scenario{} : hal_sim::load_scenario_file(scenario_file);
  });
  if (!scenario) return runtime::ServiceMain::kBadConfig;

  hal_sim::SimHalOptions options;
  options.scenario = *scenario;
  options.seed = seed;
  options.clock_id = runtime::fresh_clock_id();
  options.lockstep = lockstep;
  options.epoch_ns = lockstep ? runtime::kLockstepEpochNs : runtime::monotonic_ns();
  options.command_timeout_s = command_timeout_ms * 1e-3;
  options.fallback_after_missed = fallback_after;
  const auto hal_ptr =
      svc.load([&] { return std::make_unique<hal_sim::SimHal>(*vehicle, options); });
  if (!hal_ptr) return runtime::ServiceMain::kBadConfig;
  if (run_until_s >= 0.0 && !lockstep) {
    spdlog::error("--run-until: only a lockstep HAL can pause; this one follows the wall clock");
    return runtime::ServiceMain::kBadConfig;
  }
  if (svc.checking()) return svc.checked();
  hal_sim::SimHal& hal = **hal_ptr;

  auto& node = svc.node();
  BusSink sink(node);
  hal_sim::SimDriver::Options driver_options;
  driver_options.lockstep = lockstep;
  driver_options.step_timeout =
      std::chrono::nanoseconds(static_cast<std::int64_t>(step_timeout_ms * 1e6));
  hal_sim::SimDriver driver(hal, sink, driver_options);
  auto status_pub = node.publish(bus::topics::hal_status);
  if (lockstep) sink.every_tenth_s = [&] { status_pub.write(hal.status()); };
  auto ack_pub = node.publish(bus::topics::command_ack);
  runtime::RateLimitedLog reject_log;
  std::string last_event;
  const auto report_events = [&] {
    if (hal.last_event() == last_event) return;
    last_event = hal.last_event();
    spdlog::info("{}", last_event);
    status_pub.write(hal.status());
  };

  // A step said again is answered again (SimDriver::Options::step_repeat); the second answer is
  // neither a new command nor a new loop.
  msg::RepeatFilter commands_heard;
  node.subscribe(bus::topics::actuator_command, [&](const msg::ActuatorCommand& cmd) {
    if (commands_heard.repeat(cmd.hdr) && lockstep) return;
    const auto verdict = driver.on_actuator_command(cmd, std::chrono::steady_clock::now());
    if (verdict != hal_sim::ActuatorCommandGate::Verdict::kAccepted) {
      svc.health().count_rejected();
      reject_log.warn("actuator_command rejected ({}): {}", hal_sim::to_string(verdict),
                      hal.gate().last_reason());
    } else if (!lockstep) {
      // From the imu's publication, not its stamp (imu_publications.hpp); a command answering
      // an imu too old to be kept is timed from the stamp, which is then the lesser error.
      const std::uint64_t now = runtime::monotonic_ns();
      const std::uint64_t from =
          sink.imu_sent.published_at(cmd.hdr.origin_ns).value_or(cmd.hdr.origin_ns);
      if (now > from) svc.health().record_latency_ns(now - from);
    }
    svc.health().count_loop();
    report_events();
  });
  runtime::CommandIntake commands(svc.name(), &svc.health());
  node.subscribe(bus::topics::command, [&](const msg::Command& cmd) {
    std::string reason;
    const auto judge = [&](const msg::Command& c, const char*& r) {
      const auto bad_requests = [&] { return hal.bad_requests() + driver.bad_requests(); };
      const std::uint64_t bad_before = bad_requests();
      const std::uint8_t result =
          c.kind == msg::CMD_SIM_RUN_UNTIL
              ? driver.run_until_stamp(c.param[0], std::chrono::steady_clock::now(), reason)
              : hal.on_command(c, reason);
      if (bad_requests() != bad_before) commands.count_bad_request(c, reason);
      r = reason.c_str();
      return result;
    };
    if (auto ack = commands.answer(cmd, judge)) ack_pub.write(*ack);
    report_events();
  });
  std::uint64_t repeats_said = 0;
  std::uint64_t step_repeats_said = 0;
  runtime::RateLimitedLog repeat_log;
  runtime::StallReport stall_report("hal-sim", "the pipeline by the command watchdog");
  node.executor().add_timer(std::chrono::milliseconds(1), [&] {
    driver.on_tick(std::chrono::steady_clock::now());
    stall_report.update(driver.stalls(), driver.stalled_ns());
    if (driver.repeats() != repeats_said) {
      repeats_said = driver.repeats();
      if (repeats_said == 1 || repeats_said % 20 == 0)
        spdlog::info("the graph has not answered the first step yet: said it {} times more",
                     repeats_said);
    }
    if (driver.step_repeats() != step_repeats_said) {
      step_repeats_said = driver.step_repeats();
      repeat_log.warn("a step went unanswered for {} ms and was said again ({} so far)",
                      driver_options.step_repeat / std::chrono::milliseconds(1), step_repeats_said);
    }
    report_events();
  });
  node.executor().add_timer(std::chrono::milliseconds(100), [&] {
    // In lockstep the status goes out on sim time only, so that when it arrives, relative to
    // the pipeline's data, is the same in every run.
    if (!lockstep) status_pub.write(hal.status());
    svc.health().set_state(hal.fallback_engaged() ? msg::SERVICE_DEGRADED : msg::SERVICE_OK,
                           fmt::format("{} t={:.1f}s {}{}{}", lockstep ? "lockstep" : "realtime",
                                       hal.time_s(), hal.armed() ? "armed" : "disarmed",
                                       driver.paused() ? " paused" : "", stall_report.detail()));
  });
  spdlog::info("{} on clock {}, seed {}, {} rotors, dt {} s", lockstep ? "lockstep" : "real time",
               hal.clock_id(), seed, vehicle->rotors.size(), hal.core().dt_s());
  status_pub.write(hal.status());
  svc.health().set_state(msg::SERVICE_OK, lockstep ? "lockstep" : "realtime");
  if (run_until_s >= 0.0) {
    std::string reason;
    if (driver.run_until(run_until_s, std::chrono::steady_clock::now(), reason) !=
        msg::ACK_ACCEPTED) {
      spdlog::error("--run-until: {}", reason);
      return runtime::ServiceMain::kBadConfig;
    }
  }
  // One instant for the stamps' epoch, the driver's wall zero and the step timer's grid: the
  // tick for step k then comes k ms after it, and a stamp trails its publication only by that
  // tick's lateness, not by the start-up work between here and the first spin.
  const auto t0 = std::chrono::steady_clock::now();
  if (!lockstep) {
    hal.rebase_epoch(static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(t0.time_since_epoch()).count()));
  }
  node.executor().anchor_timers(t0);
  driver.start(t0);
  return svc.spin();
}
