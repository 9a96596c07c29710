// omni-hal-sim as a process on real DDS, with this test standing in for the rest of the
// pipeline: it answers each imu with an actuator_command carrying the imu's stamp as origin_ns.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <fstream>
#include <mutex>
#include <optional>
#include <vector>

#include "graph_fixture.hpp"
#include "omni/bus/topics.hpp"
#include "omni/model/vehicle.hpp"
#include "stand_in_node.hpp"
#include "wait.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

model::VehicleSpec x500() {
  return model::load_vehicle_file(std::string(OMNI_SOURCE_DIR) +
                                  "/deploy/vehicles/x500-gimbal.yaml");
}

// The pipeline's stand-in. Its thrust law depends on the noisy imu, so the flight depends on
// the seed as a real pipeline's would.
class Pipeline {
 public:
  explicit Pipeline(bus::QosProfile profile)
      : node_("pipeline-stand-in", options(profile)),
        cmd_pub_(node_.publish(bus::topics::actuator_command)),
        command_pub_(node_.publish(bus::topics::command)),
        hover_(x500().hover_thrust_n()) {
    node_.subscribe(bus::topics::imu, [this](const msg::Imu& imu) { on_imu(imu); });
    truth_sub_ = node_.subscribe(bus::topics::ground_truth, [this](const msg::GroundTruth& t) {
      std::lock_guard lock(mutex_);
      truth_.push_back(t);
    });
    node_.subscribe(bus::topics::hal_status, [this](const msg::HalStatus& s) {
      std::lock_guard lock(mutex_);
      status_ = s;
      has_status_ = true;
    });
    node_.subscribe(bus::topics::command_ack, [this](const msg::CommandAck& a) {
      std::lock_guard lock(mutex_);
      if (a.responder.view() == "hal-sim") acks_.push_back(a);
    });
  }

  static bus::NodeOptions options(bus::QosProfile profile) {
    bus::NodeOptions o = test_node_options();
    o.profile = profile;
    // A lockstep truth writer that matches this reader late still sends what it kept, so the
    // first steps are not lost to discovery (real-time streams keep nothing either way).
    o.late_joiner_history = true;
    return o;
  }

  // Climb at `climb` times hover until `top_m` up, then hover thrust; silent after `stop_at_m`
  // has been reached when `go_silent`.
  std::atomic<double> climb{1.25};
  std::atomic<double> top_m{1e9};
  std::atomic<bool> answering{false};
  std::atomic<bool> send_nan{false};
  // Every imu whose seq is a multiple of this is ignored when first heard, as if lost on the
  // way to a best-effort reader (bus::qos::kLockstepChain); 0 = none.
  std::atomic<std::uint64_t> lose_every{0};
  std::uint64_t lost() const { return lost_; }

  bool spin_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
    return test::spin_until(done, timeout, node_);
  }
  void send(std::uint8_t kind) {
    msg::Command c;
    c.command_id = ++command_id_;
    c.sender.assign("test");
    c.kind = kind;
    command_pub_.write(c);
  }
  bool arm() {
    return say_until_answered(
        [&] {
          spin_until([&] { return command_pub_.matched() > 0; }, 5s);
          send(msg::CMD_ARM);
        },
        [&] {
          std::lock_guard lock(mutex_);
          return !acks_.empty() && acks_.back().command_id == command_id_ &&
                 acks_.back().result == msg::ACK_ACCEPTED;
        },
        [&](auto pred, std::chrono::milliseconds each) { return spin_until(pred, each); }, 1s, 20s);
  }
  // The HAL's answer to an arm: its reason when refused, "accepted", or "" if it never answered.
  std::string arm_answer() {
    std::string answer;
    say_until_answered(
        [&] {
          spin_until([&] { return command_pub_.matched() > 0; }, 5s);
          send(msg::CMD_ARM);
        },
        [&] {
          std::lock_guard lock(mutex_);
          if (acks_.empty() || acks_.back().command_id != command_id_) return false;
          answer = acks_.back().result == msg::ACK_ACCEPTED
                       ? std::string("accepted")
                       : std::string(acks_.back().reason.view());
          return true;
        },
        [&](auto pred, std::chrono::milliseconds each) { return spin_until(pred, each); }, 1s, 20s);
    return answer;
  }
  bool wait_status(const std::function<bool(const msg::HalStatus&)>& pred,
                   std::chrono::milliseconds timeout) {
    return spin_until(
        [&] {
          std::lock_guard lock(mutex_);
          return has_status_ && pred(status_);
        },
        timeout);
  }
  std::vector<msg::GroundTruth> truth() {
    std::lock_guard lock(mutex_);
    return truth_;
  }
  msg::HalStatus status() {
    std::lock_guard lock(mutex_);
    return status_;
  }
  double altitude_m() {
    std::lock_guard lock(mutex_);
    return truth_.empty() ? 0.0 : -truth_.back().position_ned_m[2];
  }
  double climb_rate_m_s() {
    std::lock_guard lock(mutex_);
    return truth_.empty() ? 0.0 : -truth_.back().velocity_ned_m_s[2];
  }
  std::uint64_t answered() const { return answered_; }
  bool truth_matched() const { return truth_sub_.matched() > 0; }

 private:
  void on_imu(const msg::Imu& imu) {
    if (!answering) return;
    const std::uint64_t every = lose_every;
    if (every > 0 && imu.hdr.seq % every == 0 && imu.hdr.stamp_ns != lost_stamp_) {
      lost_stamp_ = imu.hdr.stamp_ns;
      ++lost_;
      return;
    }
    // The HAL may say a step again that was only slow; the answer is the same, and counted once.
    const bool again = imu.hdr.stamp_ns == last_answered_stamp_;
    last_answered_stamp_ = imu.hdr.stamp_ns;
    msg::ActuatorCommand c;
    c.hdr = {imu.hdr.stamp_ns, imu.hdr.stamp_ns, imu.hdr.seq, imu.hdr.clock_id};
    c.rotor_count = 4;
    c.armed = true;
    const double up = altitude_m();
    // Above top_m: hold there on the truth (P on height, D on climb rate), so the pipeline
    // can die from a hover rather than from a fast climb.
    const double thrust =
        up < top_m ? std::max(0.0, climb.load() * hover_ + 0.05 * imu.accel_frd_m_s2[0])
                   : std::clamp(hover_ * (1.0 + 0.5 * (top_m - up) - 0.6 * climb_rate_m_s()), 0.0,
                                1.8 * hover_);
    for (std::size_t i = 0; i < 4; ++i) c.thrust_n[i] = send_nan ? std::nan("") : thrust;
    cmd_pub_.write(c);
    if (!again) ++answered_;
  }

  bus::Node node_;
  bus::Publisher<msg::ActuatorCommand> cmd_pub_;
  bus::Publisher<msg::Command> command_pub_;
  bus::Subscription truth_sub_;
  double hover_;
  std::mutex mutex_;
  std::vector<msg::GroundTruth> truth_;
  msg::HalStatus status_{};
  bool has_status_ = false;
  std::vector<msg::CommandAck> acks_;
  std::uint64_t command_id_ = 0;
  std::atomic<std::uint64_t> answered_{0};
  std::uint64_t lost_stamp_ = 0;
  std::uint64_t last_answered_stamp_ = 0;
  std::atomic<std::uint64_t> lost_{0};
};

// Flies 1.5 s of sim time in lockstep and returns the true trajectory, step by step.
std::vector<msg::GroundTruth> lockstep_flight(std::uint64_t seed, const std::string& dds,
                                              std::uint64_t lose_every = 0,
                                              std::uint64_t* lost = nullptr) {
  Graph g;
  g.start(kHalSim, dds,
          {"--lockstep", "--qos-profile", "lockstep", "--seed", std::to_string(seed), "--scenario",
           std::string(OMNI_SOURCE_DIR) + "/deploy/scenarios/windy.yaml"});
  Pipeline p(bus::QosProfile::kLockstep);
  EXPECT_TRUE(p.wait_status([](const msg::HalStatus& s) { return s.ready && s.lockstep; }, 20s))
      << g.logs();
  EXPECT_TRUE(p.spin_until([&] { return p.truth_matched(); }, 20s)) << g.logs();
  EXPECT_TRUE(p.arm()) << g.logs();
  p.lose_every = lose_every;
  p.answering = true;
  EXPECT_TRUE(p.spin_until([&] { return p.answered() >= 1500; }, 60s)) << g.logs();
  p.answering = false;
  if (lost) *lost = p.lost();
  std::vector<msg::GroundTruth> t = p.truth();
  // Keep the steps the answered commands flew, from the first one after arming.
  std::vector<msg::GroundTruth> flown;
  for (const auto& s : t) {
    if (s.hdr.seq >= 2 && s.hdr.seq <= 1400) flown.push_back(s);
  }
  EXPECT_EQ(p.status().missed_steps, 0u);
  return flown;
}

bool same(const std::vector<msg::GroundTruth>& a, const std::vector<msg::GroundTruth>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].position_ned_m != b[i].position_ned_m || a[i].attitude_wxyz != b[i].attitude_wxyz ||
        a[i].hdr.stamp_ns != b[i].hdr.stamp_ns) {
      return false;
    }
  }
  return true;
}

class HalSimLockstep : public ::testing::TestWithParam<const char*> {};

TEST_P(HalSimLockstep, TheSameSeedFliesTheSameFlightBitForBitThroughDds) {
  const auto a = lockstep_flight(11, GetParam());
  const auto b = lockstep_flight(11, GetParam());
  ASSERT_EQ(a.size(), 1399u) << "every step's truth arrives in lockstep";
  EXPECT_LT(a.back().position_ned_m[2], -0.2) << "it flew";
  EXPECT_TRUE(same(a, b));
  const auto c = lockstep_flight(12, GetParam());
  ASSERT_EQ(c.size(), 1399u);
  EXPECT_FALSE(same(a, c)) << "another seed, other sensor noise, another flight";
}

// The pipeline reads its hops best effort; the HAL says a step again until it is answered. A
// stand-in that never heard one imu in 97 still flies every step, none missed, and the same
// flight as one that heard them all.
TEST_P(HalSimLockstep, AStepNeverHeardIsSaidAgainAndTheFlightIsTheSame) {
  const auto a = lockstep_flight(11, GetParam());
  std::uint64_t lost = 0;
  const auto b = lockstep_flight(11, GetParam(), 97, &lost);
  EXPECT_GE(lost, 14u);
  ASSERT_EQ(b.size(), 1399u);
  EXPECT_TRUE(same(a, b));
}

INSTANTIATE_TEST_SUITE_P(Backends, HalSimLockstep, ::testing::Values("fastdds", "cyclonedds"),
                         [](const auto& info) { return std::string(info.param); });

TEST(HalSimRealtime, WhenCommandsStopInFlightItLandsSoftlyAndDisarms) {
  Graph g;
  g.start(kHalSim, "fastdds", {"--realtime"});
  Pipeline p(bus::QosProfile::kRealtime);
  ASSERT_TRUE(p.wait_status([](const msg::HalStatus& s) { return s.ready; }, 20s)) << g.logs();
  p.top_m = 1.0;
  p.climb = 1.4;
  p.answering = true;  // an arm before the pipeline answers is refused (see the NaN test)
  ASSERT_TRUE(p.arm()) << g.logs();
  ASSERT_TRUE(p.spin_until([&] { return p.altitude_m() > 1.0; }, 20s)) << g.logs();
  // Settle into a hover first: the PX4-style landing takes over from there.
  p.spin_until([&] { return std::abs(p.climb_rate_m_s()) < 0.2; }, 10s);
  p.answering = false;  // the pipeline dies
  ASSERT_TRUE(p.wait_status(
      [](const msg::HalStatus& s) { return s.failsafe == msg::FAILSAFE_FALLBACK_LAND; }, 5s))
      << g.logs();
  ASSERT_TRUE(p.wait_status(
      [](const msg::HalStatus& s) { return !s.armed && s.on_ground && s.failsafe == 0; }, 30s))
      << g.logs();
  const auto t = p.truth();
  // The truth stream is best-effort in real time, so the exact touchdown sample may be
  // missing: bound the fastest descent of the whole flight instead, which a fall would break.
  double fastest_descent = 0.0;
  for (const auto& s : t) {
    if (!s.on_ground) fastest_descent = std::max(fastest_descent, s.velocity_ned_m_s[2]);
  }
  EXPECT_GT(fastest_descent, 0.3) << "it came down";
  EXPECT_LT(fastest_descent, 1.0) << "a PX4-style landing at 0.7 m/s, not a fall\n" << g.logs();
  EXPECT_NE(g.logs().find("fallback landing complete"), std::string::npos) << g.logs();
}

TEST(HalSimRealtime, NanCommandsAreRejectedCountedAndNeverFly) {
  Graph g;
  g.start(kHalSim, "cyclonedds", {"--realtime"});
  Pipeline p(bus::QosProfile::kRealtime);
  ASSERT_TRUE(p.wait_status([](const msg::HalStatus& s) { return s.ready; }, 20s)) << g.logs();
  // Answered only with NaN, the HAL has no command to fly: it will not arm.
  p.send_nan = true;
  p.answering = true;
  EXPECT_EQ(p.arm_answer(), "no recent actuator_command: the pipeline is not answering")
      << g.logs();
  // Armed on good commands at zero thrust; then NaN, which the watchdog sees as silence.
  p.climb = 0.0;
  p.send_nan = false;
  ASSERT_TRUE(p.arm()) << g.logs();
  p.send_nan = true;
  ASSERT_TRUE(
      p.wait_status([](const msg::HalStatus& s) { return s.rejected_commands >= 100; }, 20s))
      << g.logs();
  ASSERT_TRUE(p.spin_until([&] { return !p.truth().empty(); }, 20s)) << g.logs();
  const auto t = p.truth();
  for (const auto& s : t) {
    ASSERT_TRUE(std::isfinite(s.position_ned_m[2]));
    ASSERT_TRUE(s.on_ground);
  }
  EXPECT_TRUE(g.processes()[0]->running());
  EXPECT_NE(g.logs().find("not finite"), std::string::npos) << g.logs();
}

// Bring-up through the simulated HAL (issue 8: "through either HAL"): omnictl's props-off test
// spins one motor and turns one servo, by the vehicle file's numbering; the vehicle stays put.
TEST(HalSimRealtime, OmnictlActuatorTestMovesOneActuatorWithThePropsOff) {
  Graph g;
  g.start(kHalSim, "fastdds", {"--realtime"});
  bus::Node node("actuator-test-watcher", Pipeline::options(bus::QosProfile::kRealtime));
  std::array<double, 4> max_thrust{};
  std::array<double, 4> max_tilt{};
  double max_offset_m = 0.0;
  bool heard = false;
  node.subscribe(bus::topics::actuator_feedback, [&](const msg::ActuatorFeedback& f) {
    heard = true;
    for (std::size_t i = 0; i < 4; ++i) {
      max_thrust[i] = std::max(max_thrust[i], f.thrust_n[i]);
      max_tilt[i] = std::max(max_tilt[i], std::abs(f.tilt_rad[i]));
    }
  });
  node.subscribe(bus::topics::ground_truth, [&](const msg::GroundTruth& t) {
    max_offset_m = std::max(
        max_offset_m, std::hypot(t.position_ned_m[0], t.position_ned_m[1], t.position_ned_m[2]));
  });
  std::optional<msg::Health> health;
  node.subscribe(bus::topics::health, [&](const msg::Health& h) {
    if (h.service.view() == "hal-sim") health = h;
  });
  ASSERT_TRUE(spin_until([&] { return heard && health; }, 20s, node)) << g.logs();
  const auto omnictl = [&](std::vector<std::string> a) {
    std::vector<std::string> argv{kOmnictl, "--domain", std::to_string(test_domain()),
                                  "actuator-test", "--props-off"};
    argv.insert(argv.end(), a.begin(), a.end());
    Process p(std::move(argv));
    spin_until([&] { return !p.running(); }, 20s, node);
    const auto rc = p.wait(5s);
    return std::make_pair(rc.value_or(-1), p.output());
  };
  const auto motor = omnictl({"motor", "2", "0.5", "--duration", "1", "--timeout", "5"});
  const auto motor_done = std::chrono::steady_clock::now() + 1200ms;
  ASSERT_EQ(motor.first, 0) << motor.second << g.logs();
  EXPECT_NE(motor.second.find("hal-sim: ACCEPTED"), std::string::npos) << motor.second;
  // The feedback stream may lag the ack on a loaded machine: wait for what it should show.
  const double half = 0.5 * x500().rotors[2].thrust_max_n;
  // And past the test's second, so the other rotors had the whole run to move, if wrongly.
  spin_until(
      [&] {
        return std::abs(max_thrust[2] - half) < 0.1 * half &&
               std::chrono::steady_clock::now() > motor_done;
      },
      10s, node);
  EXPECT_NEAR(max_thrust[2], half, 0.1 * half) << "rotor 2 (the file's third) ran";
  for (std::size_t i : {0u, 1u, 3u}) EXPECT_EQ(max_thrust[i], 0.0) << "rotor " << i;

  const auto servo = omnictl({"servo", "1", "15", "--duration", "0.5", "--timeout", "5"});
  const auto servo_done = std::chrono::steady_clock::now() + 700ms;
  ASSERT_EQ(servo.first, 0) << servo.second << g.logs();
  spin_until(
      [&] {
        return std::abs(max_tilt[1] - 15.0 * M_PI / 180.0) < 1e-3 &&
               std::chrono::steady_clock::now() > servo_done;
      },
      10s, node);
  EXPECT_NEAR(max_tilt[1], 15.0 * M_PI / 180.0, 1e-3);
  for (std::size_t i : {0u, 2u, 3u}) EXPECT_EQ(max_tilt[i], 0.0) << "servo " << i;
  EXPECT_EQ(max_offset_m, 0.0) << "props off: nothing pushed the vehicle";

  // Asking for what cannot be is a bad input: counted in the HAL's health and logged there.
  const std::uint64_t rejected_before = health->rejected_inputs;
  const auto beyond = omnictl({"servo", "1", "60", "--timeout", "5"});
  EXPECT_EQ(beyond.first, 1) << beyond.second;
  EXPECT_NE(beyond.second.find("servo range"), std::string::npos) << beyond.second;
  EXPECT_TRUE(spin_until([&] { return health->rejected_inputs > rejected_before; }, 5s, node))
      << g.logs();
  EXPECT_NE(g.logs().find("refused: tilt beyond the servo range"), std::string::npos) << g.logs();
}

TEST(HalSimFlags, BadSettingsStopItWithTheReason) {
  const std::string domain = std::to_string(test_domain());
  const RunResult no_profile = run({kHalSim, "--domain", domain, "--lockstep"}, 20s);
  EXPECT_EQ(no_profile.exit_code, 2);
  EXPECT_NE(no_profile.output.find("--qos-profile lockstep"), std::string::npos);

  const std::string bad = ::testing::TempDir() + "/bad-scenario.yaml";
  { std::ofstream(bad) << "mocap: {latency_s: 5}\n"; }
  const RunResult bad_scenario = run({kHalSim, "--domain", domain, "--scenario", bad}, 20s);
  EXPECT_EQ(bad_scenario.exit_code, 2);
  EXPECT_NE(bad_scenario.output.find("mocap.latency_s"), std::string::npos) << bad_scenario.output;
}

}  // namespace
}  // namespace omni::test
