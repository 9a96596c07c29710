// The latency omni-hal-px4 adds between the graph and PX4: from an actuator_command written to
// the ActuatorMotors it turns into, as seen on the wire by this process (the allocator's seat
// and the uXRCE-DDS agent's seat at once, so one clock measures both ends). Run it beside
// omni-hal-px4 and omni-px4-emulator (real time): it arms through the HAL's offboard handshake,
// then answers each imu with one armed command, as the allocator does, and waits for the
// ActuatorMotors that names that imu's SensorCombined before the next one. The figure holds two
// loopback DDS hops (about 2 x 20 us, DESIGN.md §10) plus the HAL's gate, mapping and writes.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/hal_px4/px4_topics.hpp"
#include "omni/runtime/common_flags.hpp"
#include "omni/runtime/monotonic_clock.hpp"

namespace {

using namespace omni;
using Clock = std::chrono::steady_clock;
namespace px4 = px4_msgs::msg::dds_;

double pct(std::vector<std::uint64_t>& v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return static_cast<double>(v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]) *
         1e-3;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("actuator_command -> ActuatorMotors latency through a running omni-hal-px4");
  int domain = 0;
  double seconds = 5.0;
  double thrust_n = 3.0;
  app.add_option("--domain", domain)->check(CLI::Range(0, 232));
  app.add_option("--seconds", seconds, "Measuring time")
      ->check(omni::runtime::finite_range(0.5, 600.0));
  app.add_option("--thrust-n", thrust_n, "Thrust of every rotor, armed");
  CLI11_PARSE(app, argc, argv);

  bus::NodeOptions o;
  o.domain = domain;
  bus::Node node("bench-hal-px4", o);
  std::optional<msg::HalStatus> status;
  std::optional<msg::Imu> imu;
  bool fresh_imu = false;
  std::uint64_t last_sample = 0;  // timestamp_sample of the last answer (checked below)
  std::uint64_t written_ns = 0;
  std::vector<std::uint64_t> latency_ns;
  std::uint64_t sensor_us = 0;  // the SensorCombined behind the newest imu
  std::uint64_t timeouts = 0;
  const hal_px4::Px4Topics topics("");
  auto cmd_pub = node.publish(bus::topics::command);
  auto act_pub = node.publish(bus::topics::actuator_command);
  node.subscribe(bus::topics::hal_status, [&](const msg::HalStatus& s) {
    if (s.hal_kind == msg::HAL_PX4) status = s;
  });
  node.subscribe(bus::topics::imu, [&](const msg::Imu& m) {
    imu = m;
    fresh_imu = true;
  });
  node.subscribe(topics.sensor_combined,
                 [&](const px4::SensorCombined_& s) { sensor_us = s.timestamp; });
  node.subscribe(topics.actuator_motors, [&](const px4::ActuatorMotors_& m) {
    // One command in flight at a time, and the HAL sends finite motors only per accepted
    // command, so the first finite ActuatorMotors after the write is its answer.
    if (written_ns == 0 || !std::isfinite(m.control[0])) return;
    last_sample = m.timestamp_sample;
    latency_ns.push_back(runtime::monotonic_ns() - written_ns);
    written_ns = 0;
  });
  const auto spin_until = [&](auto done, std::chrono::milliseconds limit) {
    const auto end = Clock::now() + limit;
    while (!done() && Clock::now() < end) node.spin_once(std::chrono::milliseconds(2));
    return done();
  };
  if (!spin_until([&] { return status && status->ready; }, std::chrono::seconds(30))) {
    std::fprintf(stderr, "omni-hal-px4 never reported ready\n");
    return 1;
  }
  msg::ActuatorCommand c{};
  c.rotor_count = status->rotor_count;
  c.armed = true;
  c.allocator.assign("bench");
  for (std::size_t i = 0; i < c.rotor_count; ++i) c.thrust_n[i] = thrust_n;
  // The HAL's stale-command fallback would end the flight between arm and stream: answer every
  // imu from the first arm on.
  const auto answer = [&] {
    if (!fresh_imu) return false;
    fresh_imu = false;
    c.hdr = {imu->hdr.stamp_ns, imu->hdr.stamp_ns, imu->hdr.seq, imu->hdr.clock_id};
    written_ns = runtime::monotonic_ns();
    act_pub.write(c);
    return true;
  };
  msg::Command arm{};
  arm.command_id = 1;
  arm.sender.assign("bench");
  arm.target.assign("hal-px4");
  arm.kind = msg::CMD_ARM;
  for (int attempt = 0; attempt < 20 && !(status && status->armed); ++attempt) {
    arm.command_id = static_cast<std::uint64_t>(attempt) + 1;  // each try a request of its own
    cmd_pub.write(arm);
    spin_until(
        [&] {
          answer();
          return status && status->armed;
        },
        std::chrono::milliseconds(500));
  }
  if (!status || !status->armed) {
    std::fprintf(stderr, "omni-hal-px4 did not arm PX4\n");
    return 1;
  }
  latency_ns.clear();
  // The last command of the arm's wait may have come before the HAL flew, and gets no finite
  // answer: waiting 100 ms for one would leave the HAL's 50 ms deadline to land the vehicle.
  written_ns = 0;
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(seconds));
  std::uint64_t sent = 0;
  while (Clock::now() < end) {
    node.spin_once(std::chrono::milliseconds(1));
    if (written_ns != 0 && runtime::monotonic_ns() - written_ns > 100'000'000) {
      ++timeouts;
      written_ns = 0;
    }
    if (written_ns == 0 && answer()) ++sent;
  }
  msg::Command disarm = arm;
  disarm.command_id = 2;
  disarm.kind = msg::CMD_DISARM;
  cmd_pub.write(disarm);
  spin_until([] { return false; }, std::chrono::milliseconds(300));
  // PX4's pairing held: the last answer named a SensorCombined that was sent.
  if (last_sample == 0 || last_sample > sensor_us) {
    std::fprintf(stderr, "ActuatorMotors.timestamp_sample %llu names no SensorCombined\n",
                 static_cast<unsigned long long>(last_sample));
  }
  std::vector<std::uint64_t> v = latency_ns;
  const double p50 = pct(v, 0.5), p99 = pct(v, 0.99), max = v.empty() ? 0.0 : v.back() * 1e-3;
  std::printf(
      "{\"name\": \"hal_px4_added_latency\", \"backend\": \"fastdds\", \"sent\": %llu, "
      "\"received\": %zu, \"timeouts\": %llu, \"latency_us\": {\"p50\": %.1f, \"p99\": %.1f, "
      "\"max\": %.1f}}\n",
      static_cast<unsigned long long>(sent), latency_ns.size(),
      static_cast<unsigned long long>(timeouts), p50, p99, max);
  return latency_ns.empty() ? 1 : 0;
}
