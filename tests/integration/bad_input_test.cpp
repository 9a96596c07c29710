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
#include <type_traits>
#include <vector>

#include "graph_fixture.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/monotonic_clock.hpp"
#include "stand_in_node.hpp"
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

// Every rotor's thrust, speed and tilt are finite and the tilt within the gimbal's stops: the
// allocator's commands and the HAL's feedback alike.
template <class RotorMessage>
bool finite_and_bounded(const RotorMessage& m) {
  for (int i = 0; i < m.rotor_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!std::isfinite(m.thrust_n[k]) || !std::isfinite(m.speed_rad_s[k]) ||
        !std::isfinite(m.tilt_rad[k]) || std::abs(m.tilt_rad[k]) > kTiltBound_rad) {
      return false;
    }
  }
  return true;
}

// The four services, a tap on the streams they read, writers onto them, and the arm.
class GraphBadInput : public ::testing::TestWithParam<const char*> {
 protected:
  GraphBadInput() : node_("bad-input", test_node_options(GetParam())) {
    // Neither test is about the 50 ms figure: a longer watchdog keeps a descheduled stage on a
    // loaded machine from disarming the HAL in the middle of the garbage.
    g_.start(kHalSim, GetParam(), {"--command-timeout-ms", "250"});
    for (const auto* b : {&kEstimator, &kController, &kAllocator}) g_.start(*b, GetParam());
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
      if (ours_.contains(m.hdr.stamp_ns)) answered_[m.hdr.stamp_ns] = m.armed;
      keep(latest_.wrench, m);
    });
    tap(bus::topics::actuator_command, [this](const msg::ActuatorCommand& m) {
      if (m.allocator.view() == kOurAllocator) return;
      ++commands_seen_;
      if (!finite_and_bounded(m)) ++bad_commands_;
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
    ASSERT_TRUE(say_until_answered(
        [&] {
          command_pub_.write(runtime::make_command(++id, "bad-input-test", "", msg::CMD_ARM));
        },
        [&] {
          return accepted_by_all(acks_[id], {"controller", "hal-sim"});
        },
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

  // Writes a copy of the graph's latest sample on `topic`, spoiled by `how`.
  template <class T>
  std::function<void()> spoiled(std::optional<T>& latest, bus::Publisher<T>& pub,
                                std::type_identity_t<std::function<void(T&)>> how) {
    return [this, &latest, &pub, how] {
      T m = ahead(latest);
      how(m);
      pub.write(m);
    };
  }

  void pause(std::chrono::milliseconds d) { spin_for(d, node_); }

  // Writes a command for `service` of `kind` with a parameter that is not finite, each time
  // under a new id (a repeat of one id gets its first answer again, uncounted).
  std::function<void()> malformed_command(const char* service, std::uint8_t kind) {
    return [this, service, kind] {
      msg::Command c = runtime::make_command(++bad_command_id_, "bad-input-test", service, kind);
      c.param[1] = kNan;
      command_pub_.write(c);
    };
  }

  // Well formed, but asking for what cannot be.
  std::function<void()> bad_request(const char* service, std::uint8_t kind, double param,
                                    const char* text) {
    return [this, service, kind, param, text] {
      msg::Command c = runtime::make_command(++bad_command_id_, "bad-input-test", service, kind);
      c.param[0] = param;
      c.text.assign(text);
      command_pub_.write(c);
    };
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
  std::set<std::uint64_t> ours_;            // stamps of the samples this test wrote
  std::map<std::uint64_t, bool> answered_;  // of those, the ones a wrench answered: armed?
  int feedback_seen_ = 0, bad_feedback_ = 0, commands_seen_ = 0, bad_commands_ = 0;
  std::uint64_t bad_command_id_ = 1'000'000;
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
       spoiled(latest_.command, actuator_pub_,
               [](auto& m) {
                 m.allocator.assign(kOurAllocator);
                 m.thrust_n[0] = kNan;
               })},
      {"actuator_command tilted past the gimbal's stop", "hal-sim", "tilt_rad[3] = 3 outside",
       spoiled(latest_.command, actuator_pub_,
               [](auto& m) {
                 m.allocator.assign(kOurAllocator);
                 m.tilt_rad[3] = 3.0;
               })},
      {"wrench_setpoint with a NaN force", "allocator", "force_frd_n is not finite",
       spoiled(latest_.wrench, wrench_pub_, [](auto& m) { m.force_frd_n[2] = kNan; })},
      {"wrench_setpoint with a torque beyond any the rotors make", "allocator",
       "torque_frd_nm is over ten times",
       spoiled(latest_.wrench, wrench_pub_, [](auto& m) { m.torque_frd_nm[0] = 1e6; })},
      {"vehicle_state with an infinite velocity", "controller",
       "rejected vehicle_state: velocity not finite or absurd",
       spoiled(latest_.state, state_pub_, [](auto& m) { m.velocity_ned_m_s[0] = kInf; })},
      {"vehicle_state with a zero quaternion", "controller",
       "rejected vehicle_state: attitude not a unit quaternion",
       spoiled(latest_.state, state_pub_,
               [](auto& m) {
                 m.attitude_wxyz = {0.0, 0.0, 0.0, 0.0};
               })},
      {"trajectory_setpoint with a NaN position", "controller",
       "rejected trajectory_setpoint: position not finite or absurd",
       [&] {
         msg::TrajectorySetpoint m{};
         m.hdr = ahead(latest_.state).hdr;
         m.attitude_wxyz = {1.0, 0.0, 0.0, 0.0};
         m.position_valid = true;
         m.position_ned_m = {kNan, 0.0, -1.0};
         setpoint_pub_.write(m);
       }},
      {"imu with a NaN gyro", "estimator", "rejected imu: gyro not finite",
       spoiled(latest_.imu, imu_pub_, [](auto& m) { m.gyro_frd_rad_s[1] = kNan; })},
      {"imu beyond the accelerometer's full scale", "estimator",
       "rejected imu: accel beyond full scale",
       spoiled(latest_.imu, imu_pub_, [](auto& m) { m.accel_frd_m_s2[2] = 1e4; })},
      // Judged, the disarm and the land would end the flight the test goes on to check.
      {"a disarm with a NaN parameter", "hal-sim", "refused: a parameter is not finite",
       malformed_command("hal-sim", msg::CMD_DISARM)},
      {"a land with a NaN parameter", "controller", "refused: a parameter is not finite",
       malformed_command("controller", msg::CMD_LAND)},
      {"an allocator swap with a NaN parameter", "allocator", "refused: a parameter is not finite",
       malformed_command("allocator", msg::CMD_SET_ALLOCATOR)},
      {"a gain set below its range", "controller",
       "rejected command: velocity.xy_p: must be within",
       bad_request("controller", msg::CMD_SET_PARAM, -5.0, "velocity.xy_p")},
      {"a swap to an allocator there is not", "allocator", "refused: unknown allocator 'magic'",
       bad_request("allocator", msg::CMD_SET_ALLOCATOR, 0.0, "magic")},
      {"a run-until stamp before the simulation began", "hal-sim",
       "refused: run-until stamp is before the simulation's start",
       bad_request("hal-sim", msg::CMD_SIM_RUN_UNTIL, 1.0, "")},
      {"mocap_pose with a NaN position", "estimator", "rejected mocap_pose: position not finite",
       spoiled(latest_.pose, pose_pub_, [](auto& m) { m.position_ned_m[0] = kNan; })},
      {"mocap_pose with a quaternion of norm 2", "estimator",
       "rejected mocap_pose: attitude not normalised",
       spoiled(latest_.pose, pose_pub_,
               [](auto& m) {
                 m.attitude_wxyz = {2.0, 0.0, 0.0, 0.0};
               })},
  };

  for (const Garbage& bad : garbage) {
    // The count to beat is from a health report made after the last kind stopped, so that most
    // of the last kind's count is not taken for this one; the log says which check refused.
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
  const std::size_t hal_log_mark = process_["hal-sim"]->output().size();
  // From here only the test's states reach the controller: a good one still on its way has
  // 20 ms to land (it would start the hold over), well inside the HAL's watchdog.
  process_["estimator"]->signal(SIGSTOP);
  pause(20ms);
  const msg::VehicleState base = *latest_.state;
  std::uint64_t last_stamp = 0, k = 0;
  const auto bad_state = [&] {
    msg::VehicleState m = base;
    // On the HAL's real-time clock (CLOCK_MONOTONIC), so that the held wrenches are fresh to
    // its watchdog however slowly this loop runs.
    m.hdr.stamp_ns =
        std::max({base.hdr.stamp_ns + kLead_ns, runtime::monotonic_ns(), last_stamp + 1});
    m.hdr.origin_ns = m.hdr.stamp_ns;
    m.hdr.seq += ++k;
    m.velocity_ned_m_s[0] = kInf;
    last_stamp = m.hdr.stamp_ns;
    ours_.insert(last_stamp);
    state_pub_.write(m);
    pause(1ms);
  };
  // About 1 kHz of bad states until the HAL has disarmed: the controller held, then went
  // silent, and the HAL's watchdog saw a dead pipeline.
  const bool disarmed = spin_until(
      [&] {
        bad_state();
        return hal_ && !hal_->armed;
      },
      10s, node_);
  const std::uint64_t disarm_seen = last_stamp;
  // The HAL's disarm ends the silence: the controller answers again, with the zero wrench.
  const auto unarmed_answer_after = [&] {
    for (auto it = answered_.upper_bound(disarm_seen); it != answered_.end(); ++it)
      if (!it->second) return true;
    return false;
  };
  const bool answered_again = spin_until(
      [&] {
        bad_state();
        return unarmed_answer_after();
      },
      5s, node_);
  process_["estimator"]->signal(SIGCONT);
  ASSERT_TRUE(disarmed) << "the HAL never disarmed\n" << g_.logs();
  EXPECT_NE(process_["hal-sim"]->output().find("actuator commands stopped while on the ground",
                                               hal_log_mark),
            std::string::npos)
      << g_.logs();
  std::size_t held = 0;
  for (const auto& [stamp, armed] : answered_) held += armed ? 1 : 0;
  EXPECT_GT(held, 0u) << "the last wrench was not held at all";
  // controller.cpp, kHoldRejectedStates; a loss on the way only makes it fewer.
  EXPECT_LE(held, 50u) << "held for more than the bound";
  EXPECT_TRUE(answered_again) << "no zero wrench after the HAL disarmed\n" << g_.logs();
  for (auto& p : g_.processes()) EXPECT_TRUE(p->running()) << p->output();
}

INSTANTIATE_TEST_SUITE_P(Backends, GraphBadInput, ::testing::Values("fastdds", "cyclonedds"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace omni::test
