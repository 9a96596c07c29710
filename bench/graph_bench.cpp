// The whole graph as users run it (omni-launch deploy/graphs/sim.yaml), armed and hovering:
// end-to-end latency and CPU with the HAL in real time, or the realtime factor in lockstep.
//
// Measuring must not change what is measured, so this tool reads no pipeline topic (imu,
// vehicle_state, wrench_setpoint, actuator_command, ...): an extra reader would add a send per
// hop and a sixth busy process on two cores. The latency is the HAL's own (DESIGN.md §2): at
// each accepted actuator_command it records CLOCK_MONOTONIC now − origin_ns and publishes
// p50/p99/max of each second in `health`. The sim time comes from `hal_status` (10 Hz), the
// CPU from /proc/<pid>/stat of the pids the services put in `health`.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/launch/launcher_child.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/common_flags.hpp"
#include "omni/runtime/monotonic_clock.hpp"

namespace {

using namespace omni;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const std::array<const char*, 4> kServices = {"estimator", "controller", "allocator", "hal-sim"};

// utime + stime of a process, in seconds; nullopt once it is gone.
std::optional<double> cpu_seconds(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!f || !std::getline(f, text)) return std::nullopt;
  // The command name may hold spaces; the fields after it are fixed.
  const auto close = text.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Options {
  std::string mode = "realtime";
  std::string dds = "fastdds";
  int domain = 150;
  double seconds = 10.0;
  double settle_s = 2.0;
  double takeoff_m = 1.0;
  std::string launcher;
  std::string graph;
  std::string log = "graph-bench.log";
  std::vector<std::string> launch_args;
  std::string cpus;  // empty: the services run wherever the scheduler puts them
};

class Bench {
 public:
  explicit Bench(const Options& o)
      : o_(o),
        node_("bench-graph", node_options(o)),
        command_pub_(node_.publish(bus::topics::command)) {
    node_.subscribe(bus::topics::health, [this](const msg::Health& h) { on_health(h); });
    node_.subscribe(bus::topics::hal_status, [this](const msg::HalStatus& s) {
      hal_ = s;
      if (measuring_) {
        if (!first_status_) first_status_ = {runtime::monotonic_ns(), s.hdr.stamp_ns};
        last_status_ = {runtime::monotonic_ns(), s.hdr.stamp_ns};
      }
    });
    node_.subscribe(bus::topics::controller_status,
                    [this](const msg::ControllerStatus& s) { flight_mode_ = s.flight_mode; });
    node_.subscribe(bus::topics::command_ack,
                    [this](const msg::CommandAck& a) { acks_[a.command_id].push_back(a); });
  }

  int run() {
    const bool lockstep = o_.mode == "lockstep";
    std::vector<std::string> args{o_.graph,
                                  "--dds",
                                  o_.dds,
                                  "--domain",
                                  std::to_string(o_.domain),
                                  "--qos-profile",
                                  lockstep ? "lockstep" : "realtime",
                                  "--arg",
                                  lockstep ? "hal-sim=--lockstep" : "hal-sim=--realtime"};
    if (!o_.cpus.empty()) args.insert(args.end(), {"--cpus", o_.cpus});
    args.insert(args.end(), o_.launch_args.begin(), o_.launch_args.end());
    launch::LauncherChild graph(o_.launcher, args, o_.log);
    graph_ = &graph;
    if (!wait([&] { return graph_up(); }, 120s)) return fail("the graph did not come up");
    // The estimator needs its first poses before the controller lets it arm, and in real time
    // the HAL its first actuator_commands.
    bool armed = false;
    for (int attempt = 0; attempt < 60 && !armed; ++attempt) {
      const auto ack = command(msg::CMD_ARM, "", "controller", 0.0, {"hal-sim"});
      armed = ack && ack->result == msg::ACK_ACCEPTED && refusals_ == 0;
      if (!armed) wait([] { return false; }, 250ms);
    }
    if (!armed) return fail("arm refused");
    if (!wait([&] { return hal_.armed; }, 10s)) return fail("the HAL never reported armed");
    const auto takeoff = command(msg::CMD_TAKEOFF, "controller", "controller", o_.takeoff_m);
    if (!takeoff || takeoff->result != msg::ACK_ACCEPTED) return fail("takeoff refused");
    if (!wait([&] { return flight_mode_ == msg::FLIGHT_HOLD || !hal_.armed; }, 120s) ||
        flight_mode_ != msg::FLIGHT_HOLD) {
      return fail("takeoff did not reach hold");
    }
    wait([] { return false; }, std::chrono::milliseconds(static_cast<long>(o_.settle_s * 1e3)));
    if (!lockstep) probe_stamp_lag();

    // The window opens and closes on a new HAL health period, so it holds whole periods.
    std::map<std::string, double> cpu0;
    wait_hal_period();
    measuring_ = true;
    const std::uint64_t wall0 = runtime::monotonic_ns();
    for (const auto& [name, pid] : pids_) cpu0[name] = cpu_seconds(pid).value_or(0.0);
    const double launcher0 = cpu_seconds(graph.pid()).value_or(0.0);
    periods_.clear();
    const std::uint64_t missed0 = hal_.missed_steps;
    const auto need = static_cast<std::size_t>(std::max(1.0, o_.seconds));
    if (!wait([&] { return periods_.size() >= need; }, std::chrono::seconds(need * 3 + 10))) {
      return fail("the HAL stopped reporting health");
    }
    const std::uint64_t wall1 = runtime::monotonic_ns();
    std::map<std::string, double> cpu;
    double total = 0.0;
    const double wall_s = static_cast<double>(wall1 - wall0) * 1e-9;
    for (const auto& [name, pid] : pids_) {
      const auto now = cpu_seconds(pid);
      if (!now) return fail(name + " exited during the window");
      cpu[name] = (*now - cpu0[name]) / wall_s;
      total += cpu[name];
    }
    const double launcher = (cpu_seconds(graph.pid()).value_or(launcher0) - launcher0) / wall_s;
    measuring_ = false;
    const bool hovering = hal_.armed && !hal_.on_ground && flight_mode_ == msg::FLIGHT_HOLD &&
                          hal_.failsafe == msg::FAILSAFE_NONE;
    if (!hovering) return fail("not hovering at the end of the window");

    std::string cpu_json;
    for (const auto& [name, f] : cpu) {
      cpu_json += (cpu_json.empty() ? "" : ", ") + ("\"" + name + "\": ") + fmt(f, 4);
    }
    std::string out = "{\"name\": \"graph_" + o_.mode + "\", \"backend\": \"" + o_.dds + "\"" +
                      cpus_json() + ", \"rate_hz\": 1000, \"window_s\": " + fmt(wall_s, 2) +
                      ", \"cpu_fraction_of_core\": " + fmt(total, 4) + ", \"cpu\": {" + cpu_json +
                      "}, \"launcher_cpu\": " + fmt(launcher, 4) +
                      ", \"missed_steps\": " + std::to_string(hal_.missed_steps - missed0);
    if (lockstep) {
      const double sim_s =
          first_status_ && last_status_
              ? static_cast<double>(last_status_->second - first_status_->second) * 1e-9
              : 0.0;
      const double status_wall_s =
          first_status_ && last_status_
              ? static_cast<double>(last_status_->first - first_status_->first) * 1e-9
              : 0.0;
      std::vector<double> steps;
      for (const auto& p : periods_) steps.push_back(p.loop_rate_hz);
      out += ", \"sim_s\": " + fmt(sim_s, 3) +
             ", \"realtime_factor\": " + fmt(status_wall_s > 0 ? sim_s / status_wall_s : 0.0, 3) +
             ", \"steps_per_s\": " + fmt(median(steps), 0);
    } else {
      std::vector<double> p50, p99, rate;
      double p99_worst = 0, max = 0;
      std::size_t count = 0;
      for (const auto& p : periods_) {
        p50.push_back(p.latency_p50_ns * 1e-3);
        p99.push_back(p.latency_p99_ns * 1e-3);
        rate.push_back(p.loop_rate_hz);
        p99_worst = std::max(p99_worst, p.latency_p99_ns * 1e-3);
        max = std::max(max, p.latency_max_ns * 1e-3);
        count += static_cast<std::size_t>(p.loop_rate_hz + 0.5);
      }
      out += ", \"stamp_lag_us\": {\"p50\": " + fmt(lag_.p50, 1) +
             ", \"min\": " + fmt(lag_.min, 1) + ", \"max\": " + fmt(lag_.max, 1) + "}";
      out += ", \"periods\": " + std::to_string(periods_.size()) +
             ", \"commands_per_s\": " + fmt(median(rate), 1) +
             ", \"latency_us\": {\"p50\": " + fmt(median(p50), 1) +
             ", \"p99\": " + fmt(median(p99), 1) + ", \"p99_worst_second\": " + fmt(p99_worst, 1) +
             ", \"max\": " + fmt(max, 1) + "}";
    }
    std::printf("%s}\n", out.c_str());
    std::fflush(stdout);
    graph_ = nullptr;
    return 0;
  }

 private:
  // The HAL's figure is now − origin_ns, and origin_ns is the imu's stamp: the sim time the
  // sample holds, which in real time need not be when it was published (start-up offset,
  // the step timer's phase and lateness). This separates that lag from the pipeline: a
  // reader of `imu`, on its own participant, for two seconds before the window only, records
  // receipt − stamp, which is the lag plus one hop. The participant is gone (its readers
  // unmatched) before the window opens.
  void probe_stamp_lag() {
    std::vector<double> lag;
    lag.reserve(4096);
    {
      bus::Node probe("bench-graph-probe", node_options(o_));
      probe.subscribe(bus::topics::imu, [&](const msg::Imu& imu) {
        const std::uint64_t now = runtime::monotonic_ns();
        if (lag.size() < lag.capacity()) {
          lag.push_back((static_cast<double>(now) - static_cast<double>(imu.hdr.stamp_ns)) * 1e-3);
        }
      });
      const auto first = Clock::now() + 10s;
      while (lag.empty() && Clock::now() < first) probe.spin_once(5ms);
      lag.clear();
      const auto end = Clock::now() + 2s;
      while (Clock::now() < end) {
        probe.spin_once(5ms);
        if (graph_) graph_->pump();
      }
    }
    if (!lag.empty()) {
      lag_.min = *std::min_element(lag.begin(), lag.end());
      lag_.max = *std::max_element(lag.begin(), lag.end());
      lag_.p50 = median(lag);
    }
    wait([] { return false; }, 500ms);
  }

  static bus::NodeOptions node_options(const Options& o) {
    bus::NodeOptions n;
    n.backend = o.dds == "cyclonedds" ? bus::Backend::kCycloneDds : bus::Backend::kFastDds;
    n.domain = o.domain;
    n.profile = o.mode == "lockstep" ? bus::QosProfile::kLockstep : bus::QosProfile::kRealtime;
    return n;
  }

  static std::string fmt(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
  }

  std::string cpus_json() const {
    return o_.cpus.empty() ? std::string() : ", \"cpus\": \"" + o_.cpus + "\"";
  }

  int fail(const std::string& why) {
    std::fprintf(stderr, "omni-bench-graph: %s (log: %s)\n", why.c_str(), o_.log.c_str());
    std::printf("{\"name\": \"graph_%s\", \"backend\": \"%s\"%s, \"error\": \"%s\"}\n",
                o_.mode.c_str(), o_.dds.c_str(), cpus_json().c_str(), why.c_str());
    std::fflush(stdout);
    return 1;
  }

  void on_health(const msg::Health& h) {
    const std::string name(h.service.view());
    if (std::find(kServices.begin(), kServices.end(), name) == kServices.end()) return;
    state_[name] = h.state;
    pids_[name] = h.pid;
    // A state change republishes the last period's figures; only a new period counts.
    if (name == "hal-sim" && (h.latency_p50_ns != last_period_.latency_p50_ns ||
                              h.latency_max_ns != last_period_.latency_max_ns ||
                              h.loop_rate_hz != last_period_.loop_rate_hz)) {
      last_period_ = h;
      ++hal_periods_;
      if (measuring_) periods_.push_back(h);
    }
  }

  void wait_hal_period() {
    const auto seen = hal_periods_;
    wait([&] { return hal_periods_ > seen; }, 5s);
  }

  template <class F>
  bool wait(F&& done, std::chrono::milliseconds limit) {
    const auto deadline = Clock::now() + limit;
    while (!done()) {
      if (Clock::now() > deadline || (graph_ && !graph_->pump())) return false;
      node_.spin_once(5ms);
    }
    return true;
  }

  bool graph_up() {
    for (const char* s : kServices) {
      const auto it = state_.find(s);
      if (it == state_.end() ||
          (it->second != msg::SERVICE_OK && it->second != msg::SERVICE_DEGRADED)) {
        return false;
      }
    }
    return command_pub_.matched() >= 3;
  }

  // Re-sent until `primary` and every one of `also` answer: commands are not latched.
  std::optional<msg::CommandAck> command(std::uint8_t kind, const std::string& target,
                                         const std::string& primary, double p0,
                                         const std::vector<std::string>& also = {}) {
    for (int attempt = 0; attempt < 10; ++attempt) {
      const msg::Command c =
          runtime::make_command(++command_id_, "omni-bench-graph", target, kind, p0);
      command_pub_.write(c);
      std::optional<msg::CommandAck> got;
      const auto answered = [&] {
        std::size_t others = 0;
        refusals_ = 0;
        for (const auto& a : acks_[c.command_id]) {
          if (a.responder.view() == primary) got = a;
          for (const auto& o : also) others += a.responder.view() == o ? 1 : 0;
          if (a.result == msg::ACK_REJECTED || a.result == msg::ACK_FAILED) ++refusals_;
        }
        return got.has_value() && others == also.size();
      };
      if (wait(answered, 2s)) return got;
    }
    return std::nullopt;
  }

  const Options& o_;
  bus::Node node_;
  bus::Publisher<msg::Command> command_pub_;
  launch::LauncherChild* graph_ = nullptr;
  std::map<std::string, std::uint8_t> state_;
  std::map<std::string, pid_t> pids_;
  std::map<std::uint64_t, std::vector<msg::CommandAck>> acks_;
  std::uint64_t command_id_ = 0;
  int refusals_ = 0;
  msg::HalStatus hal_{};
  int flight_mode_ = -1;
  bool measuring_ = false;
  std::uint64_t hal_periods_ = 0;
  msg::Health last_period_{};
  std::vector<msg::Health> periods_;
  struct {
    double p50 = 0, min = 0, max = 0;
  } lag_;
  std::optional<std::pair<std::uint64_t, std::uint64_t>> first_status_, last_status_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "The whole graph, armed and hovering: latency and CPU in real time, or the "
      "realtime factor in lockstep; one JSON line");
  Options o;
  o.launcher = OMNI_LAUNCH_BUILD_PATH;
  o.graph = OMNI_SIM_GRAPH;
  app.add_option("mode", o.mode, "realtime or lockstep")
      ->check(CLI::IsMember({"realtime", "lockstep"}))
      ->capture_default_str();
  app.add_option("--dds", o.dds)->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--domain", o.domain)->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--seconds", o.seconds, "Measured window, in the HAL's 1 s health periods")
      ->check(omni::runtime::finite_range(1.0, 600.0))
      ->capture_default_str();
  app.add_option("--settle-s", o.settle_s, "Hover this long before measuring")
      ->capture_default_str();
  app.add_option("--takeoff-m", o.takeoff_m)
      ->check(omni::runtime::finite_range(0.3, 20.0))
      ->capture_default_str();
  app.add_option("--launcher", o.launcher, "omni-launch binary")->capture_default_str();
  app.add_option("--graph", o.graph, "Graph file")->check(CLI::ExistingFile)->capture_default_str();
  app.add_option("--log", o.log, "Where the graph's log goes")->capture_default_str();
  app.add_option("--launch-arg", o.launch_args, "Extra argument for omni-launch (repeatable)");
  app.add_option("--cpus", o.cpus,
                 "Pin every service to these CPUs (omni-launch --cpus), e.g. 1; the JSON says so");
  CLI11_PARSE(app, argc, argv);
  try {
    Bench bench(o);
    return bench.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omni-bench-graph: %s\n", e.what());
    return 2;
  }
}
