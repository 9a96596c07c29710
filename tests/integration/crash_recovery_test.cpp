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
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/monotonic_clock.hpp"
#include "process.hpp"
#include "wait.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

const char* const kServices[] = {"estimator", "controller", "allocator", "hal-sim"};

// The test's own view of the graph: the topics it judges by and a way to command it.
class Observer {
 public:
  explicit Observer(int domain)
      : node_("crash-test", options(domain)), command_(node_.publish(bus::topics::command)) {
    node_.subscribe(bus::topics::health,
                    [this](const msg::Health& h) { health_[std::string(h.service.view())] = h; });
    node_.subscribe(bus::topics::hal_status, [this](const msg::HalStatus& s) {
      hal_ = s;
      if (s.failsafe == msg::FAILSAFE_FALLBACK_LAND && fallback_stamp_ns_ == 0)
        fallback_stamp_ns_ = s.hdr.stamp_ns;
    });
    node_.subscribe(bus::topics::controller_status,
                    [this](const msg::ControllerStatus& s) { controller_ = s; });
    node_.subscribe(bus::topics::command_ack,
                    [this](const msg::CommandAck& a) { acks_[a.command_id].push_back(a); });
    truth_sub_ = node_.subscribe(bus::topics::ground_truth, [this](const msg::GroundTruth& t) {
      if (!watch_truth_ || t.on_ground) return;
      fastest_descent_ = std::max(fastest_descent_, t.velocity_ned_m_s[2]);
      // Tilt of the body z axis from the vertical, from the quaternion's x and y parts.
      const double x = t.attitude_wxyz[1], y = t.attitude_wxyz[2];
      max_tilt_deg_ = std::max(max_tilt_deg_, std::acos(1.0 - 2.0 * (x * x + y * y)) * 180 / M_PI);
    });
  }

  static bus::NodeOptions options(int domain) {
    bus::NodeOptions o;
    o.domain = domain;
    return o;
  }

  template <class Pred>
  bool until(Pred done, std::chrono::milliseconds timeout) {
    return spin_until(done, timeout, node_);
  }

  // hal-sim's own stalls so far (its health detail says "stalled N ms"): a trip after a dead
  // pipeline comes that much later, as the watchdog does not hold them against it.
  double hal_stalled_ms() const {
    const auto it = health_.find("hal-sim");
    if (it == health_.end()) return 0.0;
    const std::string_view d = it->second.detail.view();
    const auto at = d.find("stalled ");
    return at == std::string_view::npos ? 0.0 : std::atof(std::string(d.substr(at + 8)).c_str());
  }

  bool healthy(const std::string& service) const {
    const auto it = health_.find(service);
    return it != health_.end() && it->second.state == msg::SERVICE_OK;
  }
  bool all_healthy() const {
    for (const char* s : kServices)
      if (!healthy(s)) return false;
    return true;
  }
  // The landing is judged on ground_truth, a stream that keeps nothing for a late reader.
  bool watching_truth() const { return truth_sub_.matched() > 0; }

  // Sends, under a new id each time, until every one of `from` has accepted it.
  bool command(std::uint8_t kind, const std::string& target, std::vector<std::string> from,
               double p0 = 0.0) {
    return say_until_answered(
        [&] { command_.write(runtime::make_command(++id_, "crash-test", target, kind, p0)); },
        [&] { return accepted_by_all(acks_[id_], from); },
        [&](auto pred, std::chrono::milliseconds each) { return until(pred, each); }, 500ms, 20s);
  }

  // hal-sim counts a loop for each actuator_command it hears. "Healthy" says each service is up,
  // not that the pipeline's writers have matched the HAL yet; an arm before they have is
  // refused by the HAL ("no recent actuator_command"), and the controller's taken back.
  bool pipeline_answers_the_hal() const {
    const auto it = health_.find("hal-sim");
    return it != health_.end() && it->second.loop_rate_hz > 100.0;
  }

  bool take_off() {
    return until([&] { return pipeline_answers_the_hal(); }, 20s) &&
           command(msg::CMD_ARM, "", {"controller", "hal-sim"}) &&
           command(msg::CMD_TAKEOFF, "controller", {"controller"}, 1.5) &&
           until([&] { return controller_.flight_mode == msg::FLIGHT_HOLD; }, 30s);
  }

  std::map<std::string, msg::Health> health_;
  msg::HalStatus hal_{};
  msg::ControllerStatus controller_{};
  std::uint64_t fallback_stamp_ns_ = 0;
  bool watch_truth_ = false;
  double fastest_descent_ = 0.0;
  double max_tilt_deg_ = 0.0;

 private:
  bus::Node node_;
  bus::Publisher<msg::Command> command_;
  bus::Subscription truth_sub_;
  std::map<std::uint64_t, std::vector<msg::CommandAck>> acks_;
  std::uint64_t id_ = 0;
};

class CrashRecovery : public ::testing::TestWithParam<const char*> {};

TEST_P(CrashRecovery, AKilledServiceLandsTheVehicleSoftlyAndComesBackToFlyAgain) {
  const std::string victim = GetParam();
  const int domain = test_domain();
  Process launcher({OMNI_BIN_LAUNCH, OMNI_SIM_GRAPH, "--domain", std::to_string(domain)});
  Observer o(domain);
  ASSERT_TRUE(o.until([&] { return o.all_healthy() && o.watching_truth(); }, 60s))
      << launcher.output();
  ASSERT_TRUE(o.take_off()) << launcher.output();
  // A moment of steady hover, so the landing starts from the state the issue describes.
  o.until([] { return false; }, 1s);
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
