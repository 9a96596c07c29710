// A pipeline service dies in a hover, in real time (a lockstep HAL would only pause): the HAL's
// watchdog starts its PX4-style landing within 50 ms, the landing is soft, omni-launch brings
// the service back, and the same graph arms and takes off again without restarting anything
// else.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <map>

#include "domain_lease.hpp"
#include "hover_observer.hpp"
#include "omni/runtime/monotonic_clock.hpp"
#include "process.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

class CrashRecovery : public ::testing::TestWithParam<const char*> {};

TEST_P(CrashRecovery, AKilledServiceLandsTheVehicleSoftlyAndComesBackToFlyAgain) {
  const std::string victim = GetParam();
  const int domain = test_domain();
  Process launcher({OMNI_BIN_LAUNCH, OMNI_SIM_GRAPH, "--domain", std::to_string(domain)});
  Observer o(domain);
  // From a steady hover, so the landing starts from the state the issue describes.
  ASSERT_TRUE(o.hover()) << launcher.output();
  std::map<std::string, int> pids;
  for (const char* s : kServices) pids[s] = o.health_[s].pid;

  ASSERT_EQ(o.fallback_stamp_ns_, 0u) << "the HAL fell back before anything was killed\n"
                                      << launcher.output();
  o.watch_truth_ = true;
  const double stalled_before_ms = o.hal_stalled_ms();
  const std::uint64_t killed_ns = runtime::monotonic_ns();
  ASSERT_EQ(::kill(pids[victim], SIGKILL), 0);

  ASSERT_TRUE(o.until([&] { return o.fallback_stamp_ns_ != 0; }, 5s)) << launcher.output();
  // Real-time stamps are CLOCK_MONOTONIC: the HAL's own time of the trip, against the kill.
  const double trip_ms = static_cast<double>(o.fallback_stamp_ns_ - killed_ns) * 1e-6;
  RecordProperty("watchdog_trip_ms", std::to_string(trip_ms));
  // Health goes out every 100 ms: wait for one that covers the trip.
  o.until([] { return false; }, 300ms);
  const double stalled_ms = std::min(50.0, o.hal_stalled_ms() - stalled_before_ms);
  RecordProperty("hal_stalled_ms", std::to_string(stalled_ms));
  EXPECT_LE(trip_ms, 60.0 + stalled_ms)
      << "the 50 ms watchdog, plus a tick, plus what hal-sim itself stood still (" << stalled_ms
      << " ms)";

  ASSERT_TRUE(o.until([&] { return !o.hal_.armed && o.hal_.on_ground; }, 40s)) << launcher.output();
  o.watch_truth_ = false;
  EXPECT_GT(o.fastest_descent_, 0.2) << "it came down";
  EXPECT_LT(o.fastest_descent_, 1.0) << "a soft landing, not a fall\n" << launcher.output();
  EXPECT_LT(o.max_tilt_deg_, 20.0) << "no tip-over";

  ASSERT_TRUE(o.until(
      [&] {
        const auto it = o.health_.find(victim);
        return it != o.health_.end() && it->second.pid != pids[victim] && o.healthy(victim);
      },
      30s))
      << "omni-launch did not bring " << victim << " back\n"
      << launcher.output();
  EXPECT_GE(o.health_[victim].restarts, 1u);
  ASSERT_TRUE(o.until([&] { return o.all_healthy(); }, 30s)) << launcher.output();
  EXPECT_TRUE(o.until([&] { return o.controller_.flight_mode == msg::FLIGHT_DISARMED; }, 10s))
      << "flight mode " << int(o.controller_.flight_mode);

  ASSERT_TRUE(o.take_off()) << "the same graph flies again\n" << launcher.output();
  for (const char* s : kServices) {
    if (s != victim) {
      EXPECT_EQ(o.health_[s].pid, pids[s]) << s << " was restarted too";
    }
  }
  EXPECT_TRUE(o.command(msg::CMD_LAND, "controller", {"controller"}));
  launcher.signal(SIGTERM);
  EXPECT_TRUE(launcher.wait(20s).has_value());
}

INSTANTIATE_TEST_SUITE_P(PipelineServices, CrashRecovery,
                         ::testing::Values("allocator", "estimator", "controller"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace omni::test
