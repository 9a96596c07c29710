// The fastest possible pipeline for a lockstep omni-hal-sim: every imu is answered at once with
// a disarmed actuator_command carrying its stamp. Prints one JSON line with the sim time covered
// per wall second, to compare against the in-process figure of omni-bench-sim-step.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/runtime/common_flags.hpp"

int main(int argc, char** argv) {
  using namespace omni;
  CLI::App app("Answers a lockstep omni-hal-sim's imu at once and measures the sim speed");
  std::string dds = "fastdds";
  int domain = 0;
  double seconds = 5.0;
  app.add_option("--dds", dds)->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--domain", domain)->check(CLI::Range(0, 232));
  app.add_option("--seconds", seconds, "Wall time to measure over")
      ->check(omni::runtime::finite_range(0.5, 600.0));
  CLI11_PARSE(app, argc, argv);

  bus::NodeOptions o;
  o.backend = dds == "cyclonedds" ? bus::Backend::kCycloneDds : bus::Backend::kFastDds;
  o.domain = domain;
  o.profile = bus::QosProfile::kLockstep;
  bus::Node node("sim-echo", o);
  auto pub = node.publish(bus::topics::actuator_command);
  std::atomic<std::uint64_t> first_ns{0}, last_ns{0}, answered{0};
  msg::ActuatorCommand c;
  c.rotor_count = 4;
  node.subscribe(bus::topics::imu, [&](const msg::Imu& imu) {
    c.hdr = {imu.hdr.stamp_ns, imu.hdr.stamp_ns, imu.hdr.seq, imu.hdr.clock_id};
    pub.write(c);
    if (answered++ == 0) first_ns = imu.hdr.stamp_ns;
    last_ns = imu.hdr.stamp_ns;
  });
  // Skip the start (discovery, the first re-sent steps), then measure a window.
  const auto until = [&](auto t) {
    while (std::chrono::steady_clock::now() < t) node.spin_once(std::chrono::milliseconds(5));
  };
  const auto t0 = std::chrono::steady_clock::now();
  until(t0 + std::chrono::seconds(2));
  const std::uint64_t sim0 = last_ns, n0 = answered;
  const auto w0 = std::chrono::steady_clock::now();
  until(w0 + std::chrono::duration<double>(seconds));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const double sim = static_cast<double>(last_ns - sim0) * 1e-9;
  std::printf(
      "{\"name\": \"sim_lockstep_echo\", \"backend\": \"%s\", \"wall_s\": %.3f, \"sim_s\": %.3f, "
      "\"realtime_factor\": %.2f, \"steps_per_s\": %.0f}\n",
      dds.c_str(), wall, sim, sim / wall, static_cast<double>(answered - n0) / wall);
  return answered > 0 ? 0 : 1;
}
