#include "omni/fly/fly_session.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>

#include "graph_roles.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/fly/csv_writer.hpp"
#include "omni/fly/interrupt.hpp"
#include "omni/fly/mission_watch.hpp"
#include "omni/launch/graph_file.hpp"
#include "omni/launch/launcher_child.hpp"
#include "omni/launch/stop_budget.hpp"
#include "omni/msg/repeat_filter.hpp"
#include "omni/runtime/clock_id.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/monotonic_clock.hpp"

namespace omni::fly {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const std::array<const char*, 3> kServices = {"estimator", "controller", "allocator"};
constexpr auto kFlushPeriod = std::chrono::seconds(1);

// Wall-clock receipt of each imu, so the command answering it gives the pipeline's latency
// whatever the time base (sim time in lockstep). A ring indexed by stamp: only the last few
// hundred samples can still be answered.
class LatencyProbe {
 public:
  void on_imu(std::uint64_t stamp) {
    Slot& s = slots_[index(stamp)];
    s = {stamp, runtime::monotonic_ns()};
  }
  std::optional<std::uint64_t> on_command(std::uint64_t origin) const {
    const Slot& s = slots_[index(origin)];
    if (s.stamp != origin) return std::nullopt;
    return runtime::monotonic_ns() - s.received_ns;
  }

 private:
  struct Slot {
    std::uint64_t stamp = 0;
    std::uint64_t received_ns = 0;
  };
  static std::size_t index(std::uint64_t stamp) { return (stamp / 1000) % 4096; }
  std::array<Slot, 4096> slots_{};
};

template <class T>
std::unique_ptr<CsvWriter<T>> csv(const FlyOptions& o, const char* topic) {
  if (!o.record_csv) return nullptr;
  return std::make_unique<CsvWriter<T>>(o.out + "/" + topic + ".csv");
}

// Only hal-sim pauses on CMD_SIM_RUN_UNTIL; another physics process steps freely.
bool can_step(const FlyOptions& o) {
  return !o.realtime && o.physics == "hal-sim";
}

class Session {
 public:
  Session(const FlyOptions& o, const std::string& dds)
      : o_(o),
        node_("fly", node_options(o, dds)),
        command_pub_(node_.publish(bus::topics::command)) {
    // Only a flight stepped from here waits for its recording: the PX4 emulator steps as fast as
    // hal-px4 answers, and a recorder more than a writer's history behind loses samples.
    rec_.lossless = can_step(o);
    record(bus::topics::ground_truth, [this](const msg::GroundTruth& t) {
      rec_.truth.push_back(t);
      heard_sim_time(t.hdr.stamp_ns);
    });
    record(bus::topics::trajectory_reference,
           [this](const msg::TrajectorySetpoint& r) { rec_.reference.push_back(r); });
    record(bus::topics::allocator_status,
           [this](const msg::AllocatorStatus& s) { rec_.allocator.push_back(s); });
    record(bus::topics::imu, [this](const msg::Imu& i) { probe_.on_imu(i.hdr.stamp_ns); });
    record(bus::topics::actuator_command, [this](const msg::ActuatorCommand& c) {
      if (auto l = probe_.on_command(c.hdr.origin_ns)) rec_.latency_ns.push_back(*l);
      rec_.actuator.push_back(c);
      last_actuator_ns_ = std::max(last_actuator_ns_, c.hdr.origin_ns);
    });
    record(bus::topics::vehicle_state, [](const msg::VehicleState&) {});
    record(bus::topics::wrench_setpoint,
           [this](const msg::WrenchSetpoint& w) { wrench_mode_ = w.control_mode; });
    record(bus::topics::mocap_pose, [](const msg::MocapPose&) {});
    record(bus::topics::actuator_feedback, [](const msg::ActuatorFeedback&) {});
    record(bus::topics::estimator_status, [](const msg::EstimatorStatus&) {});
    record(bus::topics::controller_status,
           [this](const msg::ControllerStatus& s) { on_controller_status(s); });
    record(bus::topics::hal_status, [this](const msg::HalStatus& s) {
      hal_ = s;
      have_hal_ = true;
      // Latched: a HAL paused before we joined still tells us where it stands.
      heard_sim_time(s.hdr.stamp_ns);
    });
    record(bus::topics::command_ack,
           [this](const msg::CommandAck& a) { acks_[a.command_id].push_back(a); });
    record(bus::topics::health,
           [this](const msg::Health& h) { health_[std::string(h.service.view())] = h; });
    // Recorded only: what was asked of the graph (this flight's commands and anyone else's), the
    // simulation's clock, and an external offboard reference.
    record(bus::topics::command, [](const msg::Command&) {});
    record(bus::topics::clock, [](const msg::SimClock&) {});
    record(bus::topics::trajectory_setpoint, [](const msg::TrajectorySetpoint&) {});
  }

  static bus::NodeOptions node_options(const FlyOptions& o, const std::string& dds) {
    bus::NodeOptions n;
    n.backend = dds == "cyclonedds" ? bus::Backend::kCycloneDds : bus::Backend::kFastDds;
    n.domain = o.domain;
    n.profile = o.realtime ? bus::QosProfile::kRealtime : bus::QosProfile::kLockstep;
    // Two seconds of every 1 kHz stream: the recording keeps up through a slow disk.
    if (o.record_csv) n.min_reader_depth = 2048;
    // It may match a lockstep writer that has already written (always so with --attach): be
    // sent that writer's history rather than positioned past it (qos::kLockstepStream).
    n.late_joiner_history = true;
    return n;
  }

  // Spins (and pumps the graph's log) until `done` or the wall-clock limit; false on timeout
  // or when the graph has exited.
  bool wait(const std::function<bool()>& done, std::chrono::milliseconds limit,
            launch::LauncherChild* graph) {
    const auto deadline = Clock::now() + limit;
    while (!done()) {
      if (Clock::now() > deadline || Clock::now() > overall_deadline_ || interrupted()) {
        return false;
      }
      if (graph && !graph->pump()) return false;
      node_.spin_once(5ms);
      flush_now_and_then();
    }
    return true;
  }

  // Serves what the readers still hold once the graph is down (queued while nothing spun,
  // during the stop): the last samples of the run belong in the recording and the metrics.
  // No deadline applies, not even the flight's own.
  void drain(std::chrono::milliseconds d) {
    const auto end = Clock::now() + d;
    while (Clock::now() < end) node_.spin_once(5ms);
  }

  void set_overall_deadline(Clock::time_point t) { overall_deadline_ = t; }
  bool past_overall_deadline() const { return Clock::now() > overall_deadline_; }

  // Stepping: the HAL pauses wherever the flight has something to decide or send, so every
  // command takes effect at the same step in every run with the same seed (DESIGN.md §5),
  // whatever the machine's load. Without it the flight just waits on the wall clock.
  void enable_stepping(bool on) { stepping_ = on; }
  bool stepping() const { return stepping_; }

  // Moves the simulation on to `stamp` (the HAL's time base) and waits there until that step
  // has been answered and the rest of its data has arrived. The HAL waits for the pipeline,
  // not for this recorder, so a longer run goes in chunks: the recording is never further
  // behind than a lockstep writer keeps (qos::kLockstepStream).
  bool run_to(std::uint64_t stamp, launch::LauncherChild* graph) {
    static constexpr std::uint64_t kChunkNs = 100'000'000;
    while (sim_ns_ + kChunkNs < stamp) {
      if (!run_chunk_to(sim_ns_ + kChunkNs, graph)) return false;
    }
    return run_chunk_to(stamp, graph);
  }
  bool run_for(std::chrono::nanoseconds d, launch::LauncherChild* graph) {
    return run_to(sim_ns_ + static_cast<std::uint64_t>(d.count()), graph);
  }

  bool run_chunk_to(std::uint64_t stamp, launch::LauncherChild* graph) {
    const std::uint64_t keep = last_command_id_;
    const auto ack =
        command(msg::CMD_SIM_RUN_UNTIL, o_.physics, o_.physics, graph, static_cast<double>(stamp));
    last_command_id_ = keep;
    if (!ack || ack->result != msg::ACK_ACCEPTED) {
      spdlog::error("{} would not run until {}: {}", o_.physics, stamp,
                    ack ? std::string(ack->reason.view()) : "no answer");
      return false;
    }
    if (!wait([&] { return sim_ns_ >= stamp; }, 300s, graph)) return false;
    // A pipeline that has died never answers; the HAL then steps on by itself.
    wait([&] { return last_actuator_ns_ >= stamp; }, 1s, graph);
    settle(graph);
    return true;
  }

  // Until `done`. Stepping, the simulation moves on `chunk` at a time and `done` is judged at
  // the pauses only, so the decision falls on the same step in every run.
  bool until(const std::function<bool()>& done, std::chrono::nanoseconds chunk,
             std::chrono::milliseconds limit, launch::LauncherChild* graph) {
    if (!stepping_) return wait(done, limit, graph);
    const auto deadline = Clock::now() + limit;
    settle(graph);
    while (!done()) {
      if (Clock::now() > deadline || !run_for(chunk, graph)) return false;
    }
    return true;
  }
  // A pause between retries: sim time when stepping, wall time otherwise.
  void pass(std::chrono::milliseconds d, launch::LauncherChild* graph) {
    if (stepping_) {
      run_for(d, graph);
    } else {
      wait([] { return false; }, d, graph);
    }
  }
  bool have_hal() const { return have_hal_; }
  bool heard_truth() const { return !rec_.truth.empty(); }

  // Sends a command until `primary` (and every service in `also`) answers it: commands are
  // not latched, so one sent before a reader has matched is lost. The primary's ack, or
  // nullopt when it never came.
  std::optional<msg::CommandAck> command(std::uint8_t kind, const std::string& target,
                                         const std::string& primary, launch::LauncherChild* graph,
                                         double p0 = 0.0, const std::string& text = {},
                                         const std::vector<std::string>& also = {}) {
    for (int attempt = 0; attempt < 10; ++attempt) {
      msg::Command c = runtime::make_command(++command_id_, "omni-fly", target, kind, p0, text);
      c.hdr.stamp_ns = sim_ns_;
      command_pub_.write(c);
      std::optional<msg::CommandAck> got;
      const auto answered = [&] {
        std::size_t others = 0;
        for (const auto& a : acks_[c.command_id]) {
          if (a.responder.view() == primary) got = a;
          for (const auto& o : also) others += a.responder.view() == o ? 1 : 0;
        }
        return got.has_value() && others == also.size();
      };
      if (wait(answered, 2s, graph)) {
        last_command_id_ = c.command_id;
        return got;
      }
    }
    return std::nullopt;
  }

  // Whether any responder took the last command (accepted it, or is working on it).
  bool anyone_took_last() {
    for (const auto& a : acks_[last_command_id_]) {
      if (a.result == msg::ACK_ACCEPTED || a.result == msg::ACK_IN_PROGRESS) return true;
    }
    return false;
  }

  // Every other responder's refusal of the last command, or empty.
  std::string refusals() {
    std::string out;
    for (const auto& a : acks_[last_command_id_]) {
      if (a.result == msg::ACK_REJECTED || a.result == msg::ACK_FAILED) {
        out += fmt::format("{}: {}; ", a.responder.view(), a.reason.view());
      }
    }
    return out;
  }

  bool graph_up() {
    for (const std::string& s : {std::string(kServices[0]), std::string(kServices[1]),
                                 std::string(kServices[2]), o_.hal}) {
      const auto it = health_.find(s);
      if (it == health_.end()) return false;
      const auto st = it->second.state;
      if (st != msg::SERVICE_OK && st != msg::SERVICE_DEGRADED &&
          st != msg::SERVICE_NOT_IMPLEMENTED) {
        return false;
      }
    }
    // Whether our own reader of `command` (the recording) counts differs by backend; a command
    // is sent again until it is answered in any case.
    return command_pub_.matched() >= 3;
  }

  const msg::ControllerStatus& controller() const { return controller_; }
  int wrench_mode() const { return wrench_mode_; }
  const msg::HalStatus& hal() const { return hal_; }
  std::uint64_t repeated_samples() const {
    std::uint64_t n = 0;
    for (const auto& f : repeat_filters_) n += f.repeats();
    return n;
  }
  bool has_controller_status() const { return has_controller_; }
  std::uint64_t sim_ns() const { return sim_ns_; }
  std::uint64_t first_sim_ns() const { return first_sim_ns_; }
  FlightRecord& record() { return rec_; }
  std::vector<std::pair<std::string, std::string>> backends_by_service() const {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& [name, h] : health_) out.emplace_back(name, std::string(h.backend.view()));
    return out;
  }
  std::vector<std::pair<std::string, std::uint64_t>> rejected_by_service() const {
    std::vector<std::pair<std::string, std::uint64_t>> out;
    for (const auto& [name, h] : health_) out.emplace_back(name, h.rejected_inputs);
    return out;
  }
  void watch_mission(std::uint64_t command_id) {
    missions_.watch(command_id);
    record_mission_phase();
  }
  std::uint64_t last_command_id() const { return last_command_id_; }

  // Every file on disk as it stands; the ones that could not be written, or "".
  std::string flush_all() {
    std::string failed;
    for (const auto& f : files_) {
      if (!f->flush()) failed += (failed.empty() ? "" : ", ") + f->path();
    }
    return failed;
  }

 private:
  template <class T, class F>
  void record(const bus::Topic<T>& topic, F&& on) {
    CsvWriter<T>* writer = nullptr;
    if (auto w = csv<T>(o_, topic.name)) {
      writer = w.get();
      files_.push_back(std::move(w));
    }
    // What the HAL and the stages say again when a step goes unanswered (qos::kLockstepChain,
    // and the poses sent with the imu): each has one writer.
    const bool repeated = topic.lockstep == bus::qos::kLockstepChain ||
                          topic.name == std::string_view(bus::topics::mocap_pose.name);
    auto& filter = repeat_filters_.emplace_back();
    node_.subscribe(topic, [this, writer, &filter, repeated,
                            on = std::forward<F>(on)](const T& sample) mutable {
      if constexpr (requires { sample.hdr; }) {
        if (repeated && filter.repeat(sample.hdr)) return;
      }
      if (writer) writer->write(sample);
      on(sample);
    });
  }

  // What has been recorded is on disk within a second, whatever ends omni-fly: a hangup, a
  // second Ctrl-C during the graph's stop, a crash or SIGKILL.
  void flush_now_and_then() {
    if (Clock::now() < next_flush_) return;
    flush_all();
    next_flush_ = Clock::now() + kFlushPeriod;
  }

  // Long enough for the last step's other topics (sent before its actuator command, by other
  // writers) to land, and for a lost datagram to be repaired (10 ms heartbeat).
  void settle(launch::LauncherChild* graph) {
    wait([] { return false; }, 15ms, graph);
  }

  void heard_sim_time(std::uint64_t stamp) {
    if (first_sim_ns_ == 0) first_sim_ns_ = stamp;
    sim_ns_ = std::max(sim_ns_, stamp);
  }

  void on_controller_status(const msg::ControllerStatus& s) {
    controller_ = s;
    has_controller_ = true;
    missions_.on_status(s);
    record_mission_phase();
  }
  // The record holds the watched mission's phase as MissionWatch knows it, for the script and
  // the metrics.
  void record_mission_phase() {
    rec_.mission_start_ns = missions_.start_ns();
    rec_.mission_end_ns = missions_.end_ns();
  }

  const FlyOptions& o_;
  bus::Node node_;
  bus::Publisher<msg::Command> command_pub_;
  FlightRecord rec_;
  LatencyProbe probe_;
  std::uint64_t sim_ns_ = 0;
  std::uint64_t first_sim_ns_ = 0;
  std::uint64_t last_actuator_ns_ = 0;
  bool have_hal_ = false;
  bool stepping_ = false;
  msg::ControllerStatus controller_{};
  bool has_controller_ = false;
  msg::HalStatus hal_{};
  int wrench_mode_ = -1;
  std::map<std::uint64_t, std::vector<msg::CommandAck>> acks_;
  std::map<std::string, msg::Health> health_;
  std::uint64_t command_id_ = 0;
  std::uint64_t last_command_id_ = 0;
  MissionWatch missions_;
  Clock::time_point overall_deadline_ = Clock::time_point::max();

  std::deque<msg::RepeatFilter> repeat_filters_;  // one per recorded topic; never moved
  std::vector<std::unique_ptr<CsvFile>> files_;   // one per recorded topic
  Clock::time_point next_flush_ = Clock::now() + kFlushPeriod;
};

// Where a stepped flight first pauses: the estimate has settled on the ground by then.
constexpr double kFirstPauseS = 1.0;

std::vector<std::string> launch_args(const FlyOptions& o) {
  std::vector<std::string> a{o.graph, "--domain", std::to_string(o.domain), "--qos-profile",
                             o.realtime ? "realtime" : "lockstep"};
  // Without --dds the graph file's backends hold, service by service.
  if (!o.dds.empty()) a.insert(a.end(), {"--dds", o.dds});
  const auto arg = [&](const char* service, const std::string& flag) {
    a.push_back("--arg");
    a.push_back(std::string(service) + "=" + flag);
  };
  const char* stepping = o.realtime ? "--realtime" : "--lockstep";
  arg(o.physics.c_str(), stepping);
  if (o.hal != o.physics) arg(o.hal.c_str(), stepping);
  arg(o.physics.c_str(), "--seed=" + std::to_string(o.seed));
  if (!o.scenario.empty()) arg(o.physics.c_str(), "--scenario=" + o.scenario);
  if (!o.realtime) arg(o.physics.c_str(), fmt::format("--step-timeout-ms={}", o.step_timeout_ms));
  if (can_step(o)) arg(o.physics.c_str(), fmt::format("--run-until={}", kFirstPauseS));
  if (!o.vehicle.empty()) {
    arg(o.physics.c_str(), "--vehicle=" + o.vehicle);
    if (o.hal != o.physics) arg(o.hal.c_str(), "--vehicle=" + o.vehicle);
    for (const char* s : {"controller", "allocator"}) arg(s, "--vehicle=" + o.vehicle);
  }
  a.insert(a.end(), o.launch_args.begin(), o.launch_args.end());
  return a;
}

double seconds(std::uint64_t ns) {
  return static_cast<double>(ns) * 1e-9;
}

}  // namespace

FlyResult fly(const FlyOptions& options, FlightRecord* keep) {
  FlyOptions o = options;
  const launch::GraphSpec spec = launch::load_graph_file(o.graph);
  resolve_hal_roles(spec, o.hal, o.physics);
  FlyResult r;
  const GraphBackends backends =
      graph_backends(spec, o.dds.empty() ? dds_in_launch_args(o.launch_args) : o.dds);
  const auto wall0 = Clock::now();
  std::filesystem::create_directories(o.out);
  Session s(o, backends.node);
  s.set_overall_deadline(wall0 + std::chrono::milliseconds(static_cast<long>(o.timeout_s * 1e3)));
  launch::LauncherChild graph(o.attach ? std::string() : o.launcher, launch_args(o),
                              o.out + "/launch.log", launch::stop_budget(spec));
  std::uint64_t sim0 = 0;
  Clock::time_point wall_armed = wall0;

  // A step the script gave up on because omni-fly's own --timeout-s ran out, or because the graph
  // is gone, says so first: "allocator refused: no answer" would blame a service for either. Why
  // the graph went down is in its log (a service naming the flag or field it refused), said here
  // so that no one need open launch.log to find it. After the script the graph is down by our own
  // stop, and a crash or a failed write found then is no launcher's exit.
  bool scripting = true;
  const auto fail = [&](std::string why) {
    if (scripting && s.past_overall_deadline()) {
      why = fmt::format("timeout: --timeout-s {} ran out (at: {})", o.timeout_s, why);
    } else if (scripting && !o.attach && !graph.pump()) {
      if (why.find("omni-launch exited") == std::string::npos) {
        why = fmt::format("omni-launch exited with {} (at: {})", graph.exit_code(), why);
      }
      if (const std::string line = graph.failure_line(); !line.empty()) why += ": " + line;
    }
    r.failure = std::move(why);
    spdlog::error("{}", r.failure);
  };
  // The swaps the allocator accepted, to check against what it flew once the recording is whole.
  struct SwapTaken {
    std::size_t index;          // into r.swap_results
    std::uint64_t acked_at_ns;  // data time when the ack came: the HAL paused, or just passed
    std::string name;
  };
  std::vector<SwapTaken> swaps_taken;
  const auto fly_script = [&]() -> bool {
    if (!s.wait([&] { return s.graph_up(); }, 120s, &graph)) {
      fail(graph.pump() ? "the graph did not come up (see launch.log)"
                        : "omni-launch exited with " + std::to_string(graph.exit_code()));
      return false;
    }
    spdlog::info("graph up on {} domain {}", backend_label(s.backends_by_service()), o.domain);
    if (can_step(o)) {
      if (!s.wait([&] { return s.have_hal(); }, 30s, &graph)) {
        fail("no hal_status from " + o.physics);
        return false;
      }
      s.enable_stepping(true);
      // Launched, it has paused by itself there already; attached, it pauses where it is.
      const auto first = runtime::kLockstepEpochNs + static_cast<std::uint64_t>(kFirstPauseS * 1e9);
      if (!s.run_to(first, &graph)) {
        fail("the simulation did not reach its first pause");
        return false;
      }
    }
    // The flight is scored, and its crash judged, from ground_truth, so it starts only once the
    // recording hears it. A physics that steps by itself (the PX4 emulator) waits for no one,
    // and on a loaded machine its writers have matched ours seconds after the graph was up:
    // the whole square went unrecorded. Paused, hal-sim's history comes when they match.
    if (!s.wait([&] { return s.heard_truth(); }, 30s, &graph)) {
      fail(graph.pump() ? "no ground_truth from " + o.physics
                        : "omni-launch exited with " + std::to_string(graph.exit_code()));
      return false;
    }
    const double mode =
        o.mode == "conventional" ? msg::CONTROL_MODE_CONVENTIONAL : msg::CONTROL_MODE_OMNI;
    // The allocator first when leaving omni for conventional (it refuses a tilt-locked
    // allocator under omni mode), the mode first otherwise.
    const auto set_allocator = [&] {
      // The allocator judges a swap by the mode of the wrenches it has seen, which may lag the
      // controller's switch by a few samples: ask again a few times.
      std::optional<msg::CommandAck> ack;
      for (int attempt = 0; attempt < 10; ++attempt) {
        ack = s.command(msg::CMD_SET_ALLOCATOR, "allocator", "allocator", &graph, 0.0, o.allocator);
        if (ack && ack->result == msg::ACK_ACCEPTED) break;
        s.pass(s.stepping() ? 50ms : 300ms, &graph);
      }
      if (!ack || ack->result != msg::ACK_ACCEPTED) {
        fail("allocator " + o.allocator +
             " refused: " + (ack ? std::string(ack->reason.view()) : "no answer"));
        return false;
      }
      return true;
    };
    const auto set_mode = [&] {
      const auto ack = s.command(msg::CMD_SET_MODE, "controller", "controller", &graph, mode);
      if (!ack || ack->result != msg::ACK_ACCEPTED) {
        fail("mode " + o.mode +
             " refused: " + (ack ? std::string(ack->reason.view()) : "no answer"));
        return false;
      }
      return true;
    };
    if (o.mode == "conventional") {
      if (!set_mode() || !set_allocator()) return false;
    } else {
      if (!set_allocator() || !set_mode()) return false;
    }
    // The estimator needs its first poses before the controller lets it arm, and in real time
    // the HAL its first actuator_commands.
    std::optional<msg::CommandAck> armed;
    std::string refused;
    constexpr int kArmAttempts = 60;
    for (int attempt = 0; attempt < kArmAttempts; ++attempt) {
      armed = s.command(msg::CMD_ARM, "", "controller", &graph, 0.0, {}, {o.hal});
      refused = s.refusals();
      if (armed && armed->result == msg::ACK_ACCEPTED && refused.empty()) break;
      // The HAL and the controller judge an arm apart: one may have armed while the other
      // refused (the controller not yet hearing hal_status on a loaded machine). Left so, the HAL
      // disarms its idle motors 2 s on, and an arm the controller takes by then is cut at
      // take-off ("the HAL disarmed the motors"). Each attempt starts from both disarmed.
      if (armed && s.anyone_took_last())
        s.command(msg::CMD_DISARM, "", "controller", &graph, 0.0, {}, {o.hal});
      s.pass(250ms, &graph);
    }
    if (!armed || armed->result != msg::ACK_ACCEPTED || !refused.empty()) {
      fail("refused arm: " +
           (armed ? std::string(armed->reason.view()) + "; " + refused : "no answer"));
      return false;
    }
    if (!s.until([&] { return s.hal().armed; }, 10ms, 10s, &graph)) {
      fail("the HAL acknowledged the arm but never reported armed");
      return false;
    }
    sim0 = s.sim_ns();
    wall_armed = Clock::now();
    const auto takeoff =
        s.command(msg::CMD_TAKEOFF, "controller", "controller", &graph, o.takeoff_m);
    if (!takeoff || takeoff->result != msg::ACK_ACCEPTED) {
      fail("takeoff refused: " + (takeoff ? std::string(takeoff->reason.view()) : "no answer"));
      return false;
    }
    // A HAL that disarms during take-off (its watchdog saw the pipeline stop) ends it at once.
    const bool held =
        s.until([&] { return s.controller().flight_mode == msg::FLIGHT_HOLD || !s.hal().armed; },
                100ms, 300s, &graph);
    if (!held || s.controller().flight_mode != msg::FLIGHT_HOLD) {
      fail("takeoff did not reach hold (flight mode " + std::to_string(s.controller().flight_mode) +
           ")");
      return false;
    }
    const auto mission =
        s.command(msg::CMD_MISSION, "controller", "controller", &graph, 0.0, o.mission);
    if (!mission || mission->result != msg::ACK_ACCEPTED) {
      fail("mission refused: " + (mission ? std::string(mission->reason.view()) : "no answer"));
      return false;
    }
    s.watch_mission(s.last_command_id());
    if (!s.until([&] { return s.record().mission_start_ns != 0; }, 10ms, 60s, &graph)) {
      fail("the mission did not start");
      return false;
    }
    for (double at_s : o.marks) {
      s.record().window_start_ns.push_back(s.record().mission_start_ns +
                                           static_cast<std::uint64_t>(at_s * 1e9));
    }
    for (const auto& [at_s, name] : o.swaps) {
      const std::uint64_t when =
          s.record().mission_start_ns + static_cast<std::uint64_t>(at_s * 1e9);
      if (s.stepping()) {
        if (!s.run_to(when, &graph)) break;
      } else if (!s.wait([&] { return s.sim_ns() >= when || s.record().mission_end_ns != 0; }, 600s,
                         &graph)) {
        break;
      }
      s.record().window_start_ns.push_back(s.sim_ns());
      const auto ack =
          s.command(msg::CMD_SET_ALLOCATOR, "allocator", "allocator", &graph, 0.0, name);
      if (ack && ack->result == msg::ACK_ACCEPTED)
        swaps_taken.push_back({r.swap_results.size(), s.sim_ns(), name});
      r.swap_results.push_back(fmt::format(
          "{:.3f} {}: {}", seconds(s.sim_ns() - s.record().mission_start_ns), name,
          ack ? (ack->result == msg::ACK_ACCEPTED ? "accepted" : std::string(ack->reason.view()))
              : "no answer"));
    }
    // A mission the controller left unfinished (a failsafe's hold or landing, a HAL's fallback)
    // does not resume: waited for, it ran to --timeout-s, recording the vehicle on the ground.
    const auto cut_short = [&] {
      return s.controller().flight_mode != msg::FLIGHT_MISSION && !s.controller().mission_complete;
    };
    if (!s.until([&] { return s.record().mission_end_ns != 0 || cut_short(); }, 100ms, 900s,
                 &graph) ||
        s.record().mission_end_ns == 0) {
      fail(fmt::format("the mission did not complete (flight mode {}, controller failsafe {})",
                       s.controller().flight_mode, s.controller().failsafe));
      return false;
    }
    const auto land = s.command(msg::CMD_LAND, "controller", "controller", &graph);
    if (!land || land->result != msg::ACK_ACCEPTED) {
      fail("land refused: " + (land ? std::string(land->reason.view()) : "no answer"));
      return false;
    }
    if (!s.until(
            [&] {
              return s.controller().flight_mode == msg::FLIGHT_DISARMED && !s.hal().armed &&
                     s.hal().on_ground;
            },
            100ms, 300s, &graph)) {
      fail("the landing did not end disarmed on the ground");
      return false;
    }
    return true;
  };

  r.completed = fly_script();
  scripting = false;
  const std::uint64_t sim_end = s.sim_ns();
  const auto wall_end = Clock::now();
  // On disk before the graph's stop, which can take its services' stop timeouts: a second
  // Ctrl-C then ends omni-fly at once.
  s.flush_all();
  if (const int signo = interrupted()) {
    r.completed = false;
    fail(fmt::format("interrupted by signal {} ({})", signo, signal_name(signo)));
  }
  // What the services said they ran on (a service's own --dds, omni-launch's, an attached
  // graph's), else what the graph file would have them on.
  r.dds_by_service = s.backends_by_service();
  if (r.dds_by_service.empty()) r.dds_by_service = backends.by_service;
  r.dds = backend_label(r.dds_by_service);
  r.missed_steps = s.hal().missed_steps;
  r.repeated_samples = s.repeated_samples();
  r.rejected_by_service = s.rejected_by_service();
  for (const auto& [name, n] : r.rejected_by_service) r.rejected_inputs += n;
  graph.stop();
  s.drain(100ms);
  if (const std::string failed = s.flush_all(); !failed.empty()) {
    r.completed = false;
    // Beside the flight's own failure, not over it.
    fail((r.failure.empty() ? "" : r.failure + "; ") + "writing the recording failed: " + failed);
  }
  r.metrics = score(s.record());
  for (const auto& swap : swaps_taken) {
    const std::string flew = allocator_after(s.record().allocator, swap.acked_at_ns);
    if (flew != swap.name) {
      r.swap_results[swap.index] += flew.empty() ? ", but no allocator_status came after it"
                                                 : ", but the allocator stayed on " + flew;
    }
  }
  if (r.metrics.crashed) {
    r.completed = false;
    if (r.failure.empty()) fail("crashed: " + r.metrics.crash_reason);
  }
  if (!r.metrics.unscored_reason.empty()) {
    r.completed = false;
    fail((r.failure.empty() ? "" : r.failure + "; ") +
         "the mission cannot be scored: " + r.metrics.unscored_reason);
  }
  // From the arm; a flight that never armed, from its first sample (the HAL's time base is
  // CLOCK_MONOTONIC in real time, not zero).
  if (sim0 == 0) sim0 = s.first_sim_ns();
  r.sim_time_s = seconds(sim_end > sim0 ? sim_end - sim0 : 0);
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  r.flight_wall_time_s = std::chrono::duration<double>(wall_end - wall_armed).count();
  r.mission_start_s = seconds(s.record().mission_start_ns);
  r.mission_end_s = seconds(s.record().mission_end_ns);
  if (keep) *keep = std::move(s.record());
  return r;
}

namespace {

// The length of the well-formed UTF-8 sequence at `i` (RFC 3629: no overlong form, no surrogate,
// nothing past U+10FFFF), 0 when there is none: a service's reason cut short in the middle of a
// character by a fixed-capacity text field.
std::size_t utf8_length(const std::string& v, std::size_t i) {
  const auto at = [&](std::size_t k) { return static_cast<unsigned char>(v[i + k]); };
  const unsigned char b = at(0);
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xbf;  // the second byte's range
  if (b >= 0xc2 && b <= 0xdf) {
    n = 2;
  } else if (b >= 0xe0 && b <= 0xef) {
    n = 3;
    if (b == 0xe0) lo = 0xa0;
    if (b == 0xed) hi = 0x9f;
  } else if (b >= 0xf0 && b <= 0xf4) {
    n = 4;
    if (b == 0xf0) lo = 0x90;
    if (b == 0xf4) hi = 0x8f;
  }
  if (n == 0 || i + n > v.size() || at(1) < lo || at(1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if ((at(k) & 0xc0) != 0x80) return 0;
  }
  return n;
}

}  // namespace

// A path or a service's reason with a tab, a newline or a broken character in it stays one valid
// JSON string.
std::string json_string(const std::string& v) {
  std::string out = "\"";
  for (std::size_t i = 0; i < v.size();) {
    const auto c = static_cast<unsigned char>(v[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += v[i++];
    } else if (c < 0x20) {
      out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
      ++i;
    } else if (c < 0x80) {
      out += v[i++];
    } else if (const std::size_t n = utf8_length(v, i); n > 0) {
      out.append(v, i, n);
      i += n;
    } else {
      out += "\\ufffd";
      ++i;
    }
  }
  return out + "\"";
}

std::string report_json(const FlyOptions& o, const FlyResult& r) {
  const FlightMetrics& m = r.metrics;
  const auto str = [](const std::string& v) { return json_string(v); };
  std::string swaps = "[";
  for (std::size_t i = 0; i < r.swap_results.size(); ++i) {
    swaps += (i ? ", " : "") + str(r.swap_results[i]);
  }
  swaps += "]";
  std::string windows = "[";
  for (std::size_t i = 0; i < m.window_pos_max_m.size(); ++i) {
    windows += fmt::format("{}{:.6f}", i ? ", " : "", m.window_pos_max_m[i]);
  }
  windows += "]";
  std::string dds_by_service = "{";
  for (std::size_t i = 0; i < r.dds_by_service.size(); ++i) {
    dds_by_service += fmt::format("{}{}: {}", i ? ", " : "", str(r.dds_by_service[i].first),
                                  str(r.dds_by_service[i].second));
  }
  dds_by_service += "}";
  std::string by_service = "{";
  for (std::size_t i = 0; i < r.rejected_by_service.size(); ++i) {
    by_service += fmt::format("{}{}: {}", i ? ", " : "", str(r.rejected_by_service[i].first),
                              r.rejected_by_service[i].second);
  }
  by_service += "}";
  return fmt::format(
      "{{\n"
      "  \"vehicle\": {}, \"mission\": {}, \"mode\": {}, \"allocator\": {}, \"dds\": {},\n"
      "  \"dds_by_service\": {},\n"
      "  \"seed\": {}, \"scenario\": {}, \"lockstep\": {},\n"
      "  \"completed\": {}, \"crashed\": {}, \"failure\": {},\n"
      "  \"sim_time_s\": {:.3f}, \"wall_time_s\": {:.3f}, \"flight_wall_time_s\": {:.3f},\n"
      "  \"realtime_factor\": {:.3f},\n"
      "  \"mission_start_s\": {:.3f}, \"mission_end_s\": {:.3f},\n"
      "  \"tracking\": {{\"pos_rms_m\": {:.6f}, \"pos_max_m\": {:.6f}, \"samples\": {}}},\n"
      "  \"attitude\": {{\"max_abs_roll_deg\": {:.4f}, \"max_abs_pitch_deg\": {:.4f}, "
      "\"rms_tilt_deg\": {:.4f}, \"yaw_rms_deg\": {:.4f}}},\n"
      "  \"latency_us\": {{\"p50\": {:.1f}, \"p99\": {:.1f}, \"max\": {:.1f}}},\n"
      "  \"missed_steps\": {}, \"repeated_samples\": {}, \"rejected_inputs\": {},\n"
      "  \"rejected_by_service\": {},\n"
      "  \"saturated_fraction\": {:.6f},\n"
      "  \"max_touchdown_speed_m_s\": {:.3f}, \"swaps\": {},\n"
      "  \"window_pos_max_m\": {}\n"
      "}}\n",
      str(o.vehicle), str(o.mission), str(o.mode), str(o.allocator), str(r.dds), dds_by_service,
      o.seed, str(o.scenario), o.realtime ? "false" : "true", r.completed ? "true" : "false",
      m.crashed ? "true" : "false", str(r.failure), r.sim_time_s, r.wall_time_s,
      r.flight_wall_time_s, r.flight_wall_time_s > 0 ? r.sim_time_s / r.flight_wall_time_s : 0.0,
      r.mission_start_s, r.mission_end_s, m.pos_rms_m, m.pos_max_m, m.tracked_samples,
      m.max_abs_roll_deg, m.max_abs_pitch_deg, m.rms_tilt_deg, m.yaw_rms_deg, m.latency_us.p50,
      m.latency_us.p99, m.latency_us.max, r.missed_steps, r.repeated_samples, r.rejected_inputs,
      by_service, m.saturated_fraction, m.max_touchdown_speed_m_s, swaps, windows);
}

}  // namespace omni::fly
