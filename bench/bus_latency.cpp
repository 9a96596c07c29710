// Round-trip latency through lib/bus: `pong` echoes bench_ping to bench_pong,
// `ping` sends at a fixed rate and times each echo. Two processes, like
// ddsperf, so the figure includes the executor hand-off on both sides.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <vector>

#include "latency_summary.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/signals.hpp"
#include "omni/runtime/common_flags.hpp"
#include "omni/runtime/monotonic_clock.hpp"

namespace {

using namespace omni;
constexpr bus::Topic<msg::Imu> kPing{"bench_ping", bus::qos::kStream, bus::qos::kStream};
constexpr bus::Topic<msg::Imu> kPong{"bench_pong", bus::qos::kStream, bus::qos::kStream};

int pong(bus::Node& node) {
  auto pub = node.publish(kPong);
  node.subscribe(kPing, [&](const msg::Imu& m) { pub.write(m); });
  node.spin();
  return 0;
}

int ping(bus::Node& node, double rate_hz, double seconds, double warmup_s) {
  auto pub = node.publish(kPing);
  std::vector<std::uint64_t> rtt;
  rtt.reserve(static_cast<std::size_t>(rate_hz * seconds) + 16);
  bool measuring = false;
  auto sub = node.subscribe(kPong, [&](const msg::Imu& m) {
    if (measuring) rtt.push_back(runtime::monotonic_ns() - m.hdr.stamp_ns);
  });
  const auto match_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (pub.matched() < 1 || sub.matched() < 1) {
    if (std::chrono::steady_clock::now() > match_deadline) {
      std::cerr << "ping: no pong matched\n";
      return 1;
    }
    node.spin_once(std::chrono::milliseconds(10));
  }
  const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(1.0 / rate_hz));
  msg::Imu m;
  std::uint64_t sent = 0;
  auto next = std::chrono::steady_clock::now();
  const auto warm_end = next + std::chrono::duration<double>(warmup_s);
  const auto end = warm_end + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end && !node.executor().stopped()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= next) {
      measuring = now >= warm_end;
      m.hdr.seq++;
      m.hdr.stamp_ns = runtime::monotonic_ns();
      pub.write(m);
      if (measuring) ++sent;
      next += period;
    }
    node.spin_once(next - std::chrono::steady_clock::now());
  }
  // Let the last echoes land.
  const auto drain_end = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
  while (std::chrono::steady_clock::now() < drain_end)
    node.spin_once(std::chrono::milliseconds(10));
  const std::string name = node.options().inline_dispatch ? "bus" : "bus_spin_thread";
  std::cout << bench::latency_json(name, std::string(bus::to_string(node.options().backend)), rtt,
                                   sent, rate_hz, sizeof(msg::Imu))
            << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("lib/bus round-trip latency benchmark", "omni-bench-bus");
  runtime::CommonFlags common;
  runtime::add_common_flags(app, common);
  std::string mode;
  double rate = 1000.0, seconds = 10.0, warmup = 1.0;
  app.add_option("mode", mode, "ping or pong")->required()->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--rate", rate, "Pings per second")->check(CLI::PositiveNumber);
  app.add_option("--seconds", seconds, "Measured duration")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "Unmeasured lead-in, s")->check(CLI::NonNegativeNumber);
  std::string dispatch = "inline";
  app.add_option("--dispatch", dispatch, "Executor dispatch: inline or spin-thread")
      ->check(CLI::IsMember({"inline", "spin-thread"}));
  CLI11_PARSE(app, argc, argv);
  try {
    spdlog::set_level(spdlog::level::warn);
    bus::install_shutdown_handlers();
    bus::NodeOptions options = runtime::resolve_node_options(common);
    options.inline_dispatch = dispatch == "inline";
    bus::Node node("bench-" + mode, options);
    return mode == "pong" ? pong(node) : ping(node, rate, seconds, warmup);
  } catch (const std::exception& e) {
    std::cerr << "omni-bench-bus: " << e.what() << "\n";
    return 2;
  }
}
