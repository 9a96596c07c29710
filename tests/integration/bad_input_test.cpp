// Garbage written into a running graph from outside, on every service's inputs: each kind is
// rejected and counted in the health of the service it was meant for, no process dies, and
// nothing non-finite or out of range reaches the rotors. The logic's unit tests cover each
// check; this covers the mains that wire them to the bus and to health.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "graph_fixture.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "wait.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Marks the commands this test writes, so the HAL's readers of the allocator's are told apart.
constexpr std::string_view kOurAllocator = "bad-input-test";

// The latest sample the graph wrote on each stream a service reads; garbage is a copy of it
// with one field spoiled, stamped just after it on the graph's clock, so that the check which
// refuses it is the field's and not the clock's or the order's.
struct Latest {
  std::optional<msg::Imu> imu;
  std::optional<msg::MocapPose> pose;
  std::optional<msg::VehicleState> state;
  std::optional<msg::WrenchSetpoint> wrench;
  std::optional<msg::ActuatorCommand> command;
  bool all() const { return imu && pose && state && wrench && command; }
};

template <class T>
T just_after(T sample) {
  sample.hdr.stamp_ns += 1;
  return sample;
}

bool finite_and_bounded(const msg::ActuatorFeedback& f) {
  for (int i = 0; i < f.rotor_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!std::isfinite(f.thrust_n[k]) || !std::isfinite(f.speed_rad_s[k]) ||
        !std::isfinite(f.tilt_rad[k]) || std::abs(f.tilt_rad[k]) > 0.75) {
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

class GraphBadInput : public ::testing::TestWithParam<const char*> {};

TEST_P(GraphBadInput, EveryServiceCountsGarbageOnItsInputsAndGoesOn) {
  Graph g;
  g.start_four(GetParam());
  bus::NodeOptions opts;
  opts.domain = test_domain();
  ASSERT_TRUE(bus::parse_backend(GetParam(), opts.backend));
  bus::Node node("bad-input", opts);

  std::map<std::string, msg::Health> health;
  Latest latest;
  int feedback_seen = 0, bad_feedback = 0, commands_seen = 0, bad_commands = 0;
  const auto health_sub = node.subscribe(bus::topics::health, [&](const msg::Health& h) {
    health[std::string(h.service.view())] = h;
  });
  const auto imu_sub = node.subscribe(bus::topics::imu, [&](const msg::Imu& m) { latest.imu = m; });
  const auto pose_sub =
      node.subscribe(bus::topics::mocap_pose, [&](const msg::MocapPose& m) { latest.pose = m; });
  const auto state_sub = node.subscribe(bus::topics::vehicle_state,
                                        [&](const msg::VehicleState& m) { latest.state = m; });
  const auto wrench_sub = node.subscribe(bus::topics::wrench_setpoint,
                                         [&](const msg::WrenchSetpoint& m) { latest.wrench = m; });
  const auto command_sub =
      node.subscribe(bus::topics::actuator_command, [&](const msg::ActuatorCommand& m) {
        if (m.allocator.view() == kOurAllocator) return;
        ++commands_seen;
        if (!finite(m)) ++bad_commands;
        latest.command = m;
      });
  const auto feedback_sub =
      node.subscribe(bus::topics::actuator_feedback, [&](const msg::ActuatorFeedback& f) {
        ++feedback_seen;
        if (!finite_and_bounded(f)) ++bad_feedback;
      });
  auto imu_pub = node.publish(bus::topics::imu);
  auto pose_pub = node.publish(bus::topics::mocap_pose);
  auto state_pub = node.publish(bus::topics::vehicle_state);
  auto setpoint_pub = node.publish(bus::topics::trajectory_setpoint);
  auto wrench_pub = node.publish(bus::topics::wrench_setpoint);
  auto command_pub = node.publish(bus::topics::actuator_command);

  const std::vector<std::string> services{"hal-sim", "estimator", "controller", "allocator"};
  const auto everyone_heard = [&] {
    for (const auto& s : services)
      if (!health.contains(s)) return false;
    return latest.all() && imu_pub.matched() > 0 && pose_pub.matched() > 0 &&
           state_pub.matched() > 0 && setpoint_pub.matched() > 0 && wrench_pub.matched() > 0 &&
           command_pub.matched() > 0;
  };
  ASSERT_TRUE(spin_until(everyone_heard, 30s, node)) << g.logs();
  std::map<std::string, int> pids;
  for (const auto& s : services) {
    pids[s] = health[s].pid;
    EXPECT_EQ(health[s].rejected_inputs, 0u) << s << " rejected input before any garbage";
  }

  struct Garbage {
    const char* what;
    std::string service;
    std::function<void()> send;
  };
  const std::vector<Garbage> garbage{
      {"imu with a NaN gyro", "estimator",
       [&] {
         auto m = just_after(*latest.imu);
         m.gyro_frd_rad_s[1] = kNan;
         imu_pub.write(m);
       }},
      {"imu beyond the accelerometer's full scale", "estimator",
       [&] {
         auto m = just_after(*latest.imu);
         m.accel_frd_m_s2[2] = 1e4;
         imu_pub.write(m);
       }},
      {"mocap_pose with a NaN position", "estimator",
       [&] {
         auto m = just_after(*latest.pose);
         m.position_ned_m[0] = kNan;
         pose_pub.write(m);
       }},
      {"mocap_pose with a quaternion of norm 2", "estimator",
       [&] {
         auto m = just_after(*latest.pose);
         m.attitude_wxyz = {2.0, 0.0, 0.0, 0.0};
         pose_pub.write(m);
       }},
      {"vehicle_state with an infinite velocity", "controller",
       [&] {
         auto m = just_after(*latest.state);
         m.velocity_ned_m_s[0] = kInf;
         state_pub.write(m);
       }},
      {"vehicle_state with a zero quaternion", "controller",
       [&] {
         auto m = just_after(*latest.state);
         m.attitude_wxyz = {0.0, 0.0, 0.0, 0.0};
         state_pub.write(m);
       }},
      {"trajectory_setpoint with a NaN position", "controller",
       [&] {
         msg::TrajectorySetpoint m{};
         m.hdr = latest.state->hdr;
         m.attitude_wxyz = {1.0, 0.0, 0.0, 0.0};
         m.position_valid = true;
         m.position_ned_m = {kNan, 0.0, -1.0};
         setpoint_pub.write(m);
       }},
      {"wrench_setpoint with a NaN force", "allocator",
       [&] {
         auto m = just_after(*latest.wrench);
         m.force_frd_n[2] = kNan;
         wrench_pub.write(m);
       }},
      {"wrench_setpoint with a torque beyond any the rotors make", "allocator",
       [&] {
         auto m = just_after(*latest.wrench);
         m.torque_frd_nm[0] = 1e6;
         wrench_pub.write(m);
       }},
      {"actuator_command with a NaN thrust", "hal-sim",
       [&] {
         auto m = just_after(*latest.command);
         m.allocator.assign(kOurAllocator);
         m.thrust_n[0] = kNan;
         command_pub.write(m);
       }},
      {"actuator_command tilted past the gimbal's stop", "hal-sim",
       [&] {
         auto m = just_after(*latest.command);
         m.allocator.assign(kOurAllocator);
         m.tilt_rad[3] = 3.0;
         command_pub.write(m);
       }},
  };

  // Health is published once a second, so each kind is said every 50 ms until its count moves;
  // a loss on the best-effort streams only delays that.
  for (const Garbage& bad : garbage) {
    const std::uint64_t before = health[bad.service].rejected_inputs;
    auto next = std::chrono::steady_clock::now();
    const bool counted = spin_until(
        [&] {
          if (std::chrono::steady_clock::now() >= next) {
            bad.send();
            next += 50ms;
          }
          return health[bad.service].rejected_inputs > before;
        },
        15s, node);
    EXPECT_TRUE(counted) << bad.what << " was not counted by " << bad.service << "\n" << g.logs();
  }

  // The graph goes on as it was: every service still reports, from the same process, and its
  // outputs still flow.
  const int commands_before = commands_seen, feedback_before = feedback_seen;
  const auto pipeline_flows = [&] {
    return commands_seen > commands_before + 100 && feedback_seen > feedback_before + 10;
  };
  EXPECT_TRUE(spin_until(pipeline_flows, 10s, node)) << g.logs();
  for (const auto& s : services) {
    EXPECT_EQ(health[s].pid, pids[s]) << s << " restarted";
    EXPECT_NE(health[s].state, msg::SERVICE_ERROR) << s << ": " << health[s].last_error.view();
  }
  for (auto& p : g.processes()) EXPECT_TRUE(p->running()) << p->output();
  EXPECT_GT(feedback_seen, 0);
  EXPECT_EQ(bad_feedback, 0) << "of " << feedback_seen << " actuator_feedback samples";
  EXPECT_EQ(bad_commands, 0) << "of " << commands_seen << " allocator commands";
  // Each service says what it refused, at a limited rate.
  const std::string logs = g.logs();
  for (const char* line : {"rejected imu", "rejected mocap_pose", "input rejected",
                           "rejected wrench_setpoint", "actuator_command rejected"}) {
    EXPECT_NE(logs.find(line), std::string::npos) << line << "\n" << logs;
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, GraphBadInput, ::testing::Values("fastdds", "cyclonedds"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace omni::test
