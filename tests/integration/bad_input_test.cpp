// Garbage written into a running, armed graph from outside, on every service's inputs: each
// kind is refused by the check meant for it (the service says so), counted in the health of
// that service, no process dies, and nothing non-finite or out of range reaches the rotors.
// And a stage fed nothing but garbage hands the vehicle to the HAL's failsafe. The logic's
// unit tests cover each rule; this covers the mains that wire them to the bus, to health and
// to the log.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "graph_fixture.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/monotonic_clock.hpp"
#include "wait.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Marks the commands this test writes, so the allocator's are told apart from them.
constexpr std::string_view kOurAllocator = "bad-input-test";

// The latest sample the graph wrote on each stream a service reads. Garbage is a copy of it
// with one field spoiled, on the graph's clock and a little ahead of it: ahead of what the
// service has taken since, so that the field's check is all that stands between it and the
// rotors. (The next genuine sample or two are then refused for their order, as they should
// be.) That the field's check is the one that refused it is read from the log.
struct Latest {
  std::optional<msg::Imu> imu;
  std::optional<msg::MocapPose> pose;
  std::optional<msg::VehicleState> state;
  std::optional<msg::WrenchSetpoint> wrench;
  std::optional<msg::ActuatorCommand> command;
  bool all() const { return imu && pose && state && wrench && command; }
};

// More than the test's view of a 1 kHz stream lags the service's, well within any jump allowed;
// off the streams' 1 ms grid, so that the test's readers tell its own samples by their stamp.
constexpr std::uint64_t kLead_ns = 2'500'001;

// The X500-gimbal's rotors tilt ±40°; a little over that for the servo model's overshoot.
constexpr double kTiltBound_rad = 0.75;

bool finite_and_bounded(const msg::ActuatorFeedback& f) {
  for (int i = 0; i < f.rotor_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!std::isfinite(f.thrust_n[k]) || !std::isfinite(f.speed_rad_s[k]) ||
        !std::isfinite(f.tilt_rad[k]) || std::abs(f.tilt_rad[k]) > kTiltBound_rad) {
      return false;
    }
  }
  return true;
}

bool finite(const msg::ActuatorCommand& c) {
  for (int i = 0; i < c.rotor_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!std::isfinite(c.thrust_n[k]) || !std::isfinite(c.speed_rad_s[k]) ||
        !std::isfinite(c.tilt_rad[k])) {
      return false;
    }
  }
  return true;
}

// The four services, a tap on the streams they read, writers onto them, and the arm.
class GraphBadInput : public ::testing::TestWithParam<const char*> {
 protected:
  static bus::NodeOptions tap_options(const char* dds) {
    bus::NodeOptions o;
    o.domain = test_domain();
    if (!bus::parse_backend(dds, o.backend)) throw std::invalid_argument(dds);
    return o;
  }

  GraphBadInput() : node_("bad-input", tap_options(GetParam())) {
    g_.start_four(GetParam());
    for (std::size_t i = 0; i < services_.size(); ++i)
      process_[services_[i]] = g_.processes()[i].get();
    tap(bus::topics::health,
        [this](const msg::Health& h) { health_[std::string(h.service.view())] = h; });
    tap(bus::topics::hal_status, [this](const msg::HalStatus& s) { hal_ = s; });
    tap(bus::topics::command_ack,
        [this](const msg::CommandAck& a) { acks_[a.command_id].push_back(a); });
    tap(bus::topics::imu, [this](const msg::Imu& m) { keep(latest_.imu, m); });
    tap(bus::topics::mocap_pose, [this](const msg::MocapPose& m) { keep(latest_.pose, m); });
    tap(bus::topics::vehicle_state, [this](const msg::VehicleState& m) { keep(latest_.state, m); });
    tap(bus::topics::wrench_setpoint, [this](const msg::WrenchSetpoint& m) {
      if (ours_.contains(m.hdr.stamp_ns)) answered_.insert(m.hdr.stamp_ns);
      keep(latest_.wrench, m);
    });
    tap(bus::topics::actuator_command, [this](const msg::ActuatorCommand& m) {
      if (m.allocator.view() == kOurAllocator) return;
      ++commands_seen_;
      if (!finite(m)) ++bad_commands_;
      latest_.command = m;
    });
    tap(bus::topics::actuator_feedback, [this](const msg::ActuatorFeedback& f) {
      ++feedback_seen_;
      if (!finite_and_bounded(f)) ++bad_feedback_;
    });
  }

  // Up, and armed on the ground at idle: the HAL then runs the rotors on the allocator's
  // commands, so an accepted NaN would reach the rotor model and its feedback.
  void bring_up_and_arm() {
    // Our other writers are matched by our own readers too; the setpoint's reader is the
    // controller's alone. Garbage is said again until it is refused, so a write before a
    // service's reader matched only costs time.
    const auto graph_up = [&] {
      for (const auto& s : services_)
        if (!health_.contains(s)) return false;
      return latest_.all() && setpoint_pub_.matched() > 0 &&
             health_["hal-sim"].loop_rate_hz > 100.0;
    };
    ASSERT_TRUE(spin_until(graph_up, 30s, node_)) << g_.logs();
    for (const auto& s : services_) {
      EXPECT_EQ(health_[s].rejected_inputs, 0u) << s << " rejected input before any garbage";
    }
    std::uint64_t id = 0;
    const auto accepted_by = [&](const char* who) {
      for (const auto& a : acks_[id])
        if (a.responder.view() == who && a.result == msg::ACK_ACCEPTED) return true;
      return false;
    };
    ASSERT_TRUE(say_until_answered(
        [&] {
          command_pub_.write(runtime::make_command(++id, "bad-input-test", "", msg::CMD_ARM));
        },
        [&] { return accepted_by("controller") && accepted_by("hal-sim"); },
        [&](auto pred, std::chrono::milliseconds each) { return spin_until(pred, each, node_); },
        500ms, 30s))
        << g_.logs();
    ASSERT_TRUE(spin_until([&] { return hal_ && hal_->armed; }, 5s, node_)) << g_.logs();
  }

  // A copy of the graph's latest sample, stamped ahead of it and remembered as ours.
  template <class T>
  T ahead(const std::optional<T>& latest) {
    T m = *latest;
    m.hdr.stamp_ns += kLead_ns;
    m.hdr.origin_ns += kLead_ns;
    ours_.insert(m.hdr.stamp_ns);
    return m;
  }

  void pause(std::chrono::milliseconds d) {
    spin_until([] { return false; }, d, node_);
  }

  template <class T, class F>
  void tap(const bus::Topic<T>& topic, F f) {
    subs_.push_back(node_.subscribe(topic, std::move(f)));
  }
  template <class T>
  void keep(std::optional<T>& latest, const T& m) {
    if (!ours_.contains(m.hdr.stamp_ns)) latest = m;
  }

  Graph g_;
  const std::vector<std::string> services_{"hal-sim", "estimator", "controller", "allocator"};
  std::map<std::string, Process*> process_;
  bus::Node node_;
  std::vector<bus::Subscription> subs_;
  std::map<std::string, msg::Health> health_;
  std::optional<msg::HalStatus> hal_;
  std::map<std::uint64_t, std::vector<msg::CommandAck>> acks_;
  Latest latest_;
  std::set<std::uint64_t> ours_;      // stamps of the samples this test wrote
  std::set<std::uint64_t> answered_;  // of those, the ones a wrench_setpoint answered
  int feedback_seen_ = 0, bad_feedback_ = 0, commands_seen_ = 0, bad_commands_ = 0;
  bus::Publisher<msg::Command> command_pub_ = node_.publish(bus::topics::command);
  bus::Publisher<msg::Imu> imu_pub_ = node_.publish(bus::topics::imu);
  bus::Publisher<msg::MocapPose> pose_pub_ = node_.publish(bus::topics::mocap_pose);
  bus::Publisher<msg::VehicleState> state_pub_ = node_.publish(bus::topics::vehicle_state);
  bus::Publisher<msg::TrajectorySetpoint> setpoint_pub_ =
      node_.publish(bus::topics::trajectory_setpoint);
  bus::Publisher<msg::WrenchSetpoint> wrench_pub_ = node_.publish(bus::topics::wrench_setpoint);
  bus::Publisher<msg::ActuatorCommand> actuator_pub_ = node_.publish(bus::topics::actuator_command);
};

TEST_P(GraphBadInput, EveryServiceRefusesCountsAndSaysWhatWasWrongAndGoesOn) {
  ASSERT_NO_FATAL_FAILURE(bring_up_and_arm());

  struct Garbage {
    const char* what;
    std::string service;
    const char* says;  // in that service's log: the check meant for this kind refused it
    std::function<void()> send;
  };
  // From the HAL up: a refused sample is still answered, with its stamp, and the next stage
  // down may refuse that answer for its order; those stages are then checked already.
  const std::vector<Garbage> garbage{
      {"actuator_command with a NaN thrust", "hal-sim", "thrust_n[0] is not finite",
       [&] {
         auto m = ahead(latest_.command);
         m.allocator.assign(kOurAllocator);
         m.thrust_n[0] = kNan;
         actuator_pub_.write(m);
       }},
      {"actuator_command tilted past the gimbal's stop", "hal-sim", "tilt_rad[3] = 3 outside",
       [&] {
         auto m = ahead(latest_.command);
         m.allocator.assign(kOurAllocator);
         m.tilt_rad[3] = 3.0;
         actuator_pub_.write(m);
       }},
      {"wrench_setpoint with a NaN force", "allocator", "force_frd_n is not finite",
       [&] {
         auto m = ahead(latest_.wrench);
         m.force_frd_n[2] = kNan;
         wrench_pub_.write(m);
       }},
      {"wrench_setpoint with a torque beyond any the rotors make", "allocator",
       "torque_frd_nm is over ten times",
       [&] {
         auto m = ahead(latest_.wrench);
         m.torque_frd_nm[0] = 1e6;
         wrench_pub_.write(m);
       }},
      {"vehicle_state with an infinite velocity", "controller", "velocity not finite or absurd",
       [&] {
         auto m = ahead(latest_.state);
         m.velocity_ned_m_s[0] = kInf;
         state_pub_.write(m);
       }},
      {"vehicle_state with a zero quaternion", "controller", "attitude not a unit quaternion",
       [&] {
         auto m = ahead(latest_.state);
         m.attitude_wxyz = {0.0, 0.0, 0.0, 0.0};
         state_pub_.write(m);
       }},
      {"trajectory_setpoint with a NaN position", "controller", "position not finite or absurd",
       [&] {
         msg::TrajectorySetpoint m{};
         m.hdr = ahead(latest_.state).hdr;
         m.attitude_wxyz = {1.0, 0.0, 0.0, 0.0};
         m.position_valid = true;
         m.position_ned_m = {kNan, 0.0, -1.0};
         setpoint_pub_.write(m);
       }},
      {"imu with a NaN gyro", "estimator", "rejected imu: gyro not finite",
       [&] {
         auto m = ahead(latest_.imu);
         m.gyro_frd_rad_s[1] = kNan;
         imu_pub_.write(m);
       }},
      {"imu beyond the accelerometer's full scale", "estimator",
       "rejected imu: accel beyond full scale",
       [&] {
         auto m = ahead(latest_.imu);
         m.accel_frd_m_s2[2] = 1e4;
         imu_pub_.write(m);
       }},
      {"mocap_pose with a NaN position", "estimator", "rejected mocap_pose: position not finite",
       [&] {
         auto m = ahead(latest_.pose);
         m.position_ned_m[0] = kNan;
         pose_pub_.write(m);
       }},
      {"mocap_pose with a quaternion of norm 2", "estimator",
       "rejected mocap_pose: attitude not normalised",
       [&] {
         auto m = ahead(latest_.pose);
         m.attitude_wxyz = {2.0, 0.0, 0.0, 0.0};
         pose_pub_.write(m);
       }},
  };

  for (const Garbage& bad : garbage) {
    // The count to beat is from a health report made after the last kind stopped, so a count
    // still on its way from that one is not taken for this one.
    pause(100ms);
    const std::uint64_t seq_at_stop = health_[bad.service].hdr.seq;
    ASSERT_TRUE(spin_until([&] { return health_[bad.service].hdr.seq > seq_at_stop; }, 10s, node_))
        << bad.service << " stopped reporting\n"
        << g_.logs();
    const std::uint64_t before = health_[bad.service].rejected_inputs;
    const std::size_t log_mark = process_[bad.service]->output().size();
    const auto said = [&] {
      return process_[bad.service]->output().find(bad.says, log_mark) != std::string::npos;
    };
    // Said every 50 ms until counted and logged: the log is rate-limited to a line a second.
    auto next = std::chrono::steady_clock::now();
    const bool refused = spin_until(
        [&] {
          if (std::chrono::steady_clock::now() >= next) {
            bad.send();
            next += 50ms;
          }
          return health_[bad.service].rejected_inputs > before && said();
        },
        15s, node_);
    EXPECT_TRUE(refused) << bad.what << ": counted "
                         << health_[bad.service].rejected_inputs - before << ", said \"" << bad.says
                         << "\" " << said() << ", by " << bad.service << "\n"
                         << g_.logs();
  }

  // The graph goes on as it was: every service reports again, its outputs still flow, and the
  // HAL is still armed on the allocator's commands.
  std::map<std::string, std::uint64_t> seq_after;
  for (const auto& s : services_) seq_after[s] = health_[s].hdr.seq;
  const int commands_before = commands_seen_, feedback_before = feedback_seen_;
  const auto goes_on = [&] {
    for (const auto& s : services_)
      if (health_[s].hdr.seq <= seq_after[s]) return false;
    return commands_seen_ > commands_before + 100 && feedback_seen_ > feedback_before + 100;
  };
  EXPECT_TRUE(spin_until(goes_on, 10s, node_)) << g_.logs();
  for (const auto& s : services_) {
    EXPECT_NE(health_[s].state, msg::SERVICE_ERROR) << s << ": " << health_[s].last_error.view();
  }
  for (auto& p : g_.processes()) EXPECT_TRUE(p->running()) << p->output();
  EXPECT_TRUE(hal_ && hal_->armed) << g_.logs();
  EXPECT_EQ(bad_feedback_, 0) << "of " << feedback_seen_ << " actuator_feedback samples";
  EXPECT_EQ(bad_commands_, 0) << "of " << commands_seen_ << " allocator commands";
}

// An estimator that sends only garbage, armed: the controller holds its last wrench for a
// bounded run of bad states, then says nothing, and the HAL's watchdog takes the vehicle (on
// the ground, it disarms). Once the HAL has disarmed, bad states are answered again.
TEST_P(GraphBadInput, ARunOfBadStatesArmedHandsTheVehicleToTheHal) {
  ASSERT_NO_FATAL_FAILURE(bring_up_and_arm());
  // Something to hold: an armed wrench from a good state, and the HAL's armed status heard by
  // the controller (before both, it answers bad states with the zero wrench, as it should).
  ASSERT_TRUE(spin_until([&] { return latest_.wrench->armed; }, 5s, node_)) << g_.logs();
  pause(300ms);
  // From here only the test's states reach the controller, at once: a gap of 50 ms without
  // any would trip the HAL's watchdog before the run.
  const std::optional<msg::VehicleState> base = latest_.state;
  process_["estimator"]->signal(SIGSTOP);
  // Bad states at about 1 kHz until the HAL has disarmed and a little after.
  std::vector<std::uint64_t> stamps;
  std::size_t sent_when_disarmed = 0;
  for (std::uint64_t k = 1;
       k <= 2000 && (sent_when_disarmed == 0 || stamps.size() < sent_when_disarmed + 20); ++k) {
    msg::VehicleState m = *base;
    // On the HAL's real-time clock (CLOCK_MONOTONIC), so that the held wrenches are fresh to
    // its watchdog however slowly this loop runs; odd, off the graph's 1 ms grid.
    m.hdr.stamp_ns = std::max(base->hdr.stamp_ns + kLead_ns, runtime::monotonic_ns()) | 1;
    if (!stamps.empty()) m.hdr.stamp_ns = std::max(m.hdr.stamp_ns, stamps.back() + 2);
    m.hdr.origin_ns = m.hdr.stamp_ns;
    m.hdr.seq += k;
    m.velocity_ned_m_s[0] = kInf;
    ours_.insert(m.hdr.stamp_ns);
    stamps.push_back(m.hdr.stamp_ns);
    state_pub_.write(m);
    pause(1ms);
    if (sent_when_disarmed == 0 && hal_ && !hal_->armed) sent_when_disarmed = stamps.size();
  }
  pause(200ms);
  ASSERT_GT(sent_when_disarmed, 0u) << "the HAL never disarmed\n" << g_.logs();
  EXPECT_NE(process_["hal-sim"]->output().find("actuator commands stopped while on the ground"),
            std::string::npos)
      << g_.logs();
  // Held, then silent: the first run of unanswered states (a loss is a short one) starts after
  // at most 50 answers (controller.cpp, kHoldRejectedStates) and lasts until the HAL's trip.
  constexpr std::size_t kNone = SIZE_MAX;
  std::size_t silent_from = kNone, run = 0, held = 0;
  for (std::size_t i = 0; i < sent_when_disarmed && silent_from == kNone; ++i) {
    if (answered_.contains(stamps[i])) {
      ++held;
      run = 0;  // a short gap was losses, not the silence
    } else if (++run == 10) {
      silent_from = i + 1 - run;
    }
  }
  ASSERT_NE(silent_from, kNone) << "no silence in the " << sent_when_disarmed
                                << " states before the HAL disarmed; " << answered_.size()
                                << " answered\n"
                                << g_.logs();
  EXPECT_GT(held, 0u) << "the last wrench was not held at all";
  EXPECT_LE(held, 50u) << "held for more than the bound";
  // The HAL's disarm ends the silence: the controller answers again, with the zero wrench.
  int answered_after = 0;
  for (std::size_t i = sent_when_disarmed; i < stamps.size(); ++i)
    answered_after += answered_.contains(stamps[i]) ? 1 : 0;
  EXPECT_GT(answered_after, 0) << "still silent after the HAL disarmed\n" << g_.logs();
  process_["estimator"]->signal(SIGCONT);
  for (auto& p : g_.processes()) EXPECT_TRUE(p->running()) << p->output();
}

INSTANTIATE_TEST_SUITE_P(Backends, GraphBadInput, ::testing::Values("fastdds", "cyclonedds"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace omni::test
