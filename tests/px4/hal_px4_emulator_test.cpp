// omni-hal-px4 against the PX4 emulator, as separate processes on real DDS:
// the offboard handshake and its timing, refusals and their acks, the
// stale-command fallback, pilot takeover, and refusing a PX4 whose layout is
// not 1.16's. Time bounds are loose (a loaded 2-core machine); the exact
// deadline rule is checked over data time in offboard_link_test.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <unistd.h>

#include "domain_lease.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/hal_px4/px4_topics.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/monotonic_clock.hpp"
#include "process.hpp"
#include "stand_in_node.hpp"
#include "wait.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace px4 = px4_msgs::msg::dds_;
namespace Cmd = px4_msgs::msg::VehicleCommand_Constants;
namespace AckC = px4_msgs::msg::VehicleCommandAck_Constants;

constexpr int kDeadlineMs = 250;

std::vector<std::string> base_args(const std::string& bin, const std::string& dds = "fastdds") {
  return {bin, "--domain", std::to_string(test_domain()), "--dds", dds};
}

struct Observed {
  Clock::time_point at;
  std::uint32_t command = 0;
  bool finite = false;
  float control0 = 0.f;
};

// The graph's side (what the controller and omnictl would do) plus a tap on
// what the HAL sends PX4.
struct Rig {
  std::unique_ptr<Process> emulator;
  std::unique_ptr<Process> hal;
  bus::Node node{"px4-test", test_node_options()};
  hal_px4::Px4Topics topics{""};
  std::optional<msg::HalStatus> status;
  std::optional<msg::Imu> imu;
  double min_accel_z = 0.0;  // the strongest upward specific force seen
  std::vector<msg::CommandAck> acks;
  std::vector<Observed> motors;
  std::vector<Observed> commands;
  bus::Publisher<msg::Command> command_pub = node.publish(bus::topics::command);
  bus::Publisher<msg::ActuatorCommand> actuator_pub = node.publish(bus::topics::actuator_command);
  std::vector<bus::Subscription> subs;
  std::uint64_t next_id = 1;
  std::string hal_name = "hal-px4";  // its --name: the commands' target

  // The emulator stays on Fast DDS, as PX4's agent is; the HAL may use either backend.
  explicit Rig(std::vector<std::string> emulator_extra = {}, const std::string& hal_dds = "fastdds",
               int deadline_ms = kDeadlineMs, std::vector<std::string> hal_extra = {}) {
    subs.push_back(node.subscribe(bus::topics::hal_status, [this](const msg::HalStatus& s) {
      if (s.hal_kind == msg::HAL_PX4) status = s;
    }));
    subs.push_back(node.subscribe(bus::topics::imu, [this](const msg::Imu& m) {
      imu = m;
      min_accel_z = std::min(min_accel_z, m.accel_frd_m_s2[2]);
    }));
    subs.push_back(node.subscribe(bus::topics::command_ack,
                                  [this](const msg::CommandAck& a) { acks.push_back(a); }));
    subs.push_back(node.subscribe(topics.actuator_motors, [this](const px4::ActuatorMotors_& m) {
      motors.push_back({Clock::now(), 0, std::isfinite(m.control[0]), m.control[0]});
    }));
    subs.push_back(node.subscribe(topics.vehicle_command, [this](const px4::VehicleCommand_& c) {
      commands.push_back({Clock::now(), c.command, true, c.param1});
    }));
    auto em = base_args(OMNI_BIN_PX4_EMULATOR);
    em.insert(em.end(), emulator_extra.begin(), emulator_extra.end());
    emulator = std::make_unique<Process>(em);
    // A deadline a loaded 2-core machine keeps; 50 ms is checked over data
    // time in offboard_link_test.
    auto h = base_args(OMNI_BIN_HAL_PX4, hal_dds);
    h.insert(h.end(), {"--command-deadline-ms", std::to_string(deadline_ms)});
    h.insert(h.end(), hal_extra.begin(), hal_extra.end());
    hal_args = h;
    hal = std::make_unique<Process>(h);
  }
  std::vector<std::string> hal_args;

  std::string logs() const {
    return "---- emulator\n" + emulator->output() + "---- hal-px4\n" + hal->output();
  }

  // PX4 rebooted: the emulator stops, nothing comes for `down`, and a new one starts, its clock
  // read from its own boot.
  void reboot_emulator(std::chrono::milliseconds down, const std::vector<std::string>& extra = {}) {
    emulator->signal(SIGTERM);
    ASSERT_TRUE(emulator->wait(10s).has_value()) << logs();
    spin_for(down);
    auto em = base_args(OMNI_BIN_PX4_EMULATOR);
    em.insert(em.end(), extra.begin(), extra.end());
    emulator = std::make_unique<Process>(em);
  }

  // Like the allocator, which answers every imu whether armed or not: while
  // set, every wait keeps actuator_command flowing at about 100 Hz.
  bool streaming = false;
  double streaming_thrust_n = 5.0;
  // Set: every command answers this sample, as a pipeline that has fallen behind would.
  std::optional<msg::StampHeader> answering;
  Clock::time_point last_sent{};

  template <class Pred>
  bool spin_until(Pred p, std::chrono::milliseconds timeout) {
    return test::spin_until(
        [&] {
          if (streaming && Clock::now() > last_sent + 10ms) {
            send_actuator(streaming_thrust_n);
            last_sent = Clock::now();
          }
          return p();
        },
        timeout, node);
  }
  // A wait with nothing to wait for, streaming as every wait does.
  void spin_for(std::chrono::milliseconds d) {
    spin_until([] { return false; }, d);
  }

  std::uint64_t send(std::uint8_t kind, double param1 = 0.0, std::string_view target = {}) {
    msg::Command c{};
    c.command_id = next_id++;
    c.kind = kind;
    c.param[1] = param1;
    c.sender.assign("px4-test");
    c.target.assign(target.empty() ? std::string_view(hal_name) : target);
    command_pub.write(c);
    return c.command_id;
  }

  // Said again, under a new id, until the HAL answers it at all; returns the final answer.
  std::optional<msg::CommandAck> command(std::uint8_t kind, std::chrono::milliseconds timeout,
                                         double param1 = 0.0) {
    std::uint64_t id = 0;
    const bool heard = say_until_answered(
        [&] { id = send(kind, param1); },
        [&] {
          return std::any_of(acks.begin(), acks.end(),
                             [&](const msg::CommandAck& a) { return a.command_id == id; });
        },
        [&](auto pred, std::chrono::milliseconds each) { return spin_until(pred, each); }, 1s,
        timeout);
    if (!heard) return std::nullopt;
    return final_ack(id, timeout);
  }

  // PX4 counts only the heartbeat it has heard, and the HAL times it from its first write: an
  // arm refused for a heartbeat too short (by PX4, TEMPORARILY_REJECTED, or by the HAL) is
  // tried again, as a user would. Any other refusal is the answer.
  std::optional<msg::CommandAck> arm(std::chrono::milliseconds timeout = 20s) {
    std::optional<msg::CommandAck> ack;
    for (int attempt = 0; attempt < 5; ++attempt) {
      ack = command(msg::CMD_ARM, timeout);
      if (!ack || ack->result == msg::ACK_ACCEPTED) return ack;
      const std::string_view why = ack->reason.view();
      if (why.find("TEMPORARILY_REJECTED") == std::string_view::npos &&
          why.find("heartbeat has run") == std::string_view::npos)
        return ack;
      std::fprintf(stderr, "arm refused (%s); trying again\n",
                   std::string(ack->reason.view()).c_str());
      spin_for(500ms);
    }
    return ack;
  }

  std::optional<msg::CommandAck> final_ack(std::uint64_t id, std::chrono::milliseconds timeout) {
    std::optional<msg::CommandAck> got;
    spin_until(
        [&] {
          for (const auto& a : acks) {
            if (a.command_id == id && a.result != msg::ACK_IN_PROGRESS) got = a;
          }
          return got.has_value();
        },
        timeout);
    return got;
  }

  void send_actuator(double thrust_n) {
    if (!imu) return;
    msg::ActuatorCommand c{};
    c.hdr = answering ? *answering : imu->hdr;
    c.rotor_count = 4;
    c.armed = true;
    for (int i = 0; i < 4; ++i) {
      c.thrust_n[i] = thrust_n;
      c.tilt_rad[i] = 0.1;
    }
    actuator_pub.write(c);
  }

  // Keeps the graph's actuator_command flowing (100 Hz) for `d`.
  void stream(std::chrono::milliseconds d, double thrust_n = 5.0) {
    const auto end = Clock::now() + d;
    while (Clock::now() < end) {
      send_actuator(thrust_n);
      const auto next = Clock::now() + 10ms;
      while (Clock::now() < next) node.spin_once(2ms);
    }
  }

  // Every endpoint the test judges by has matched: a tap that matched late would miss
  // what it is there to see.
  bool all_matched() const {
    return command_pub.matched() > 0 && actuator_pub.matched() > 0 &&
           std::all_of(subs.begin(), subs.end(),
                       [](const bus::Subscription& s) { return s.matched() > 0; });
  }

  void ready_to_arm() {
    ASSERT_TRUE(spin_until([&] { return status && status->ready && imu && all_matched(); }, 40s))
        << "hal-px4 never became ready\n"
        << logs();
    // PX4 wants more than 1 s of heartbeat; the HAL has sent it since start-up.
    spin_for(1300ms);
  }

  // omnictl's actuator test of a motor at 0.2 of thrust_max; the HAL's final answer.
  std::optional<msg::CommandAck> motor_test(double duration_s, double rotor = 0) {
    msg::Command c = runtime::make_command(next_id++, "px4-test", hal_name, msg::CMD_ACTUATOR_TEST);
    c.param[0] = rotor;  // rotor 0: the vehicle file's motor output 0, PX4's Motor1
    c.param[1] = 0.2;
    c.param[2] = 0;  // a motor
    c.param[3] = duration_s;
    command_pub.write(c);
    return final_ack(c.command_id, 10s);
  }
  // The emulator (PX4) was told to release motor `n`'s test (PX4's numbering, from 1).
  bool motor_test_released(int n) {
    const std::string line = "actuator test: motor " + std::to_string(n) + " released";
    return spin_until([&] { return emulator->output().find(line) != std::string::npos; }, 5s);
  }

  void arm_when_ready() {
    ASSERT_NO_FATAL_FAILURE(ready_to_arm());
    streaming = true;
    const auto ack = arm();
    ASSERT_TRUE(ack) << logs();
    ASSERT_EQ(ack->result, msg::ACK_ACCEPTED) << ack->reason.view() << "\n" << logs();
    ASSERT_TRUE(spin_until([&] { return status && status->armed; }, 10s)) << logs();
  }
};

void arm_fly_and_fall_back(const std::string& hal_dds) {
  Rig rig({}, hal_dds);
  ASSERT_NO_FATAL_FAILURE(rig.arm_when_ready());
  // 1.3 times the X500's hover thrust: the emulated vehicle must lift off.
  constexpr double kThrust = 6.5;
  rig.stream(600ms, kThrust);
  int finite = 0;
  float last = 0.f;
  const auto count_finite = [&] {
    finite = 0;
    for (const auto& m : rig.motors) {
      if (m.finite) {
        ++finite;
        last = m.control0;
      }
    }
  };
  // A loaded machine may need longer for PX4's round trip to show in the imu.
  rig.streaming_thrust_n = kThrust;
  rig.spin_until(
      [&] {
        count_finite();
        return finite > 10 && rig.min_accel_z < -4.0 * kThrust / 2.045 + 0.5;
      },
      5s);
  ASSERT_GT(finite, 10) << rig.logs();
  // 6.5 N of the X500's 13 N, times the emulator's battery scale 1.05.
  EXPECT_NEAR(last, kThrust / 13.0 * 1.05, 1e-3);
  // Through PX4's thrust curve, the motors and the sagging battery back to
  // 4 x 6.5 N on 2.045 kg: the HAL's imu shows the climb's specific force.
  EXPECT_NEAR(rig.min_accel_z, -4.0 * kThrust / 2.045, 0.5) << rig.logs();

  rig.streaming = false;
  const auto stopped = Clock::now();
  std::optional<Clock::time_point> land_at;
  ASSERT_TRUE(rig.spin_until(
      [&] {
        for (const auto& c : rig.commands) {
          if (c.command == Cmd::VEHICLE_CMD_NAV_LAND && !land_at) land_at = c.at;
        }
        return land_at.has_value();
      },
      10s))
      << rig.logs();
  const double latency_ms = std::chrono::duration<double, std::milli>(*land_at - stopped).count();
  std::printf("stale actuator_command to VehicleCommand NAV_LAND: %.1f ms\n", latency_ms);
  ASSERT_GT(latency_ms, 0.0) << "the fallback fired while commands were flowing (a stall longer "
                                "than the deadline)\n"
                             << rig.logs();
  // The deadline + one 50 ms heartbeat, with room for a loaded machine.
  EXPECT_LT(latency_ms, kDeadlineMs + 50.0 + 500.0);
  ASSERT_TRUE(rig.spin_until(
      [&] { return rig.status && rig.status->failsafe == msg::FAILSAFE_FALLBACK_LAND; }, 5s));
  rig.spin_for(200ms);
  for (const auto& m : rig.motors) {
    if (m.at > *land_at + 20ms) {
      EXPECT_FALSE(m.finite) << "setpoints after the fallback";
    }
  }
  // The emulator's land detector disarms, and the HAL reports it.
  EXPECT_TRUE(rig.spin_until([&] { return rig.status && !rig.status->armed; }, 10s)) << rig.logs();

  // Every finite setpoint named the SensorCombined it answered (PX4's pairing).
  std::string line;
  std::string disarmed_line;
  rig.spin_until(
      [&] {
        const std::string out = rig.emulator->output();
        const auto at = out.rfind(", paired ");
        if (at == std::string::npos) return false;
        line = out.substr(at + 2, out.find('\n', at) - at - 2);
        disarmed_line = out.substr(out.rfind("finite while disarmed", at));
        return !line.starts_with("paired 0 ");
      },
      5s);
  unsigned long paired = 0;
  unsigned long unpaired = 1;
  ASSERT_EQ(std::sscanf(line.c_str(), "paired %lu unpaired %lu", &paired, &unpaired), 2) << line;
  EXPECT_GT(paired, 10u) << line;
  EXPECT_EQ(unpaired, 0u) << line;
  // And the emulator never saw a finite motor value while PX4 was disarmed.
  EXPECT_TRUE(disarmed_line.starts_with("finite while disarmed 0,")) << disarmed_line;
}

TEST(HalPx4Emulator, ArmsInOffboardThenFallsBackToLandWhenCommandsStop) {
  arm_fly_and_fall_back("fastdds");
}

TEST(HalPx4Emulator, SameWithTheHalOnCycloneDds) {
  arm_fly_and_fall_back("cyclonedds");
}

// hal-px4 killed in flight and started again at once, as omni-launch's restart: always does. The
// new one fed PX4's offboard heartbeat from its start, so PX4's own offboard-loss failsafe
// (COM_OF_LOSS_T) never came and it flew on the dead HAL's last outputs. Now the new HAL finds
// PX4 armed in a flight it did not start and commands the fallback's Land itself.
TEST(HalPx4Emulator, AHalRestartedInFlightLandsPx4) {
  // PX4's own loss timeout past the new HAL's start on a loaded machine: the Land must be the
  // HAL's, not PX4's after COM_OF_LOSS_T.
  Rig rig({"--com-of-loss-t", "60"});
  ASSERT_NO_FATAL_FAILURE(rig.arm_when_ready());
  rig.stream(600ms, 6.5);
  rig.hal->signal(SIGKILL);
  ASSERT_TRUE(rig.hal->wait(10s).has_value());
  rig.commands.clear();
  rig.status.reset();
  rig.hal = std::make_unique<Process>(rig.hal_args);
  // The graph goes on commanding, as the allocator would.
  rig.streaming = true;
  ASSERT_TRUE(rig.spin_until(
      [&] {
        return std::any_of(rig.commands.begin(), rig.commands.end(), [](const Observed& c) {
          return c.command == Cmd::VEHICLE_CMD_NAV_LAND;
        });
      },
      15s))
      << "the restarted HAL left PX4 in offboard\n"
      << rig.logs();
  EXPECT_TRUE(rig.spin_until(
      [&] { return rig.status && rig.status->failsafe == msg::FAILSAFE_FALLBACK_LAND; }, 5s))
      << rig.logs();
  EXPECT_NE(rig.hal->output().find("a flight this HAL did not start"), std::string::npos)
      << rig.logs();
  // PX4 lands and disarms, and the HAL reports it.
  EXPECT_TRUE(rig.spin_until([&] { return rig.status && !rig.status->armed; }, 20s)) << rig.logs();
}

TEST(HalPx4Emulator, PilotTakeoverStopsSetpointsAtOnce) {
  Rig rig;
  ASSERT_NO_FATAL_FAILURE(rig.arm_when_ready());
  rig.stream(300ms);
  rig.emulator->signal(SIGUSR1);
  std::optional<Clock::time_point> seen;
  const auto until = Clock::now() + 10s;
  while (!seen && Clock::now() < until) {
    rig.stream(20ms);
    if (rig.status && rig.status->failsafe == msg::FAILSAFE_PILOT_TAKEOVER) seen = Clock::now();
  }
  ASSERT_TRUE(seen) << rig.logs();
  rig.stream(300ms);  // the graph keeps commanding; the HAL must not pass it on
  for (const auto& m : rig.motors) {
    if (m.at > *seen + 20ms) {
      EXPECT_FALSE(m.finite) << "setpoints after the takeover";
    }
  }
  // Re-entry is explicit: arming again puts PX4 back in offboard, at the first try.
  const auto ack = rig.command(msg::CMD_ARM, 20s);
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->result, msg::ACK_ACCEPTED) << ack->reason.view();
}

// The poses EKF2 is fed are the ones the estimator's config takes, on the graph's clock, and as
// rotations.
TEST(HalPx4Emulator, MocapPosesReachEkf2WithinTheEstimatorsLimitsOnTheGraphClockNormalised) {
  const std::string config =
      ::testing::TempDir() + "/hal-px4-limits-" + std::to_string(::getpid()) + ".yaml";
  { std::ofstream(config) << "limits: {quaternion_norm_tolerance: 0.01}\n"; }
  Rig rig({}, "fastdds", kDeadlineMs, {"--estimator-config", config});
  std::vector<px4::VehicleOdometry_> forwarded;
  rig.subs.push_back(
      rig.node.subscribe(rig.topics.vehicle_visual_odometry,
                         [&](const px4::VehicleOdometry_& o) { forwarded.push_back(o); }));
  auto pose_pub = rig.node.publish(bus::topics::mocap_pose);
  // Off by 0.4 %: refused by the default tolerance (0.1 %), taken by this config's 1 %; off by
  // 2 %: refused by both; on another clock, or a minute ahead of the imu: refused. Each says
  // which it is by its x.
  const auto send = [&](double w, double x, bool foreign_clock = false,
                        std::uint64_t ahead_ns = 0) {
    msg::MocapPose p{};
    p.hdr.clock_id = rig.imu->hdr.clock_id + (foreign_clock ? 1 : 0);
    p.hdr.stamp_ns =
        ahead_ns + static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                  Clock::now().time_since_epoch())
                                                  .count());
    p.position_ned_m = {x, 0.0, -1.0};
    p.attitude_wxyz = {w, 0.0, 0.0, 0.0};
    p.mean_error_m = 0.0005;
    p.tracking_valid = true;
    pose_pub.write(p);
  };
  auto next_send = Clock::now();
  const bool reached = rig.spin_until(
      [&] {
        if (rig.imu && Clock::now() >= next_send) {
          send(1.004, 1.0);
          send(1.02, 2.0);
          send(1.0, 3.0, true);
          send(1.0, 4.0, false, 60'000'000'000);  // a minute ahead of the imu
          next_send = Clock::now() + 20ms;
        }
        return forwarded.size() >= 5;
      },
      20s);
  std::remove(config.c_str());
  ASSERT_TRUE(reached) << rig.logs();
  for (const auto& o : forwarded) {
    EXPECT_FLOAT_EQ(o.position[0], 1.0f) << "a pose beyond the tolerance or clock reached EKF2";
    EXPECT_NEAR(std::sqrt(o.q[0] * o.q[0] + o.q[1] * o.q[1] + o.q[2] * o.q[2] + o.q[3] * o.q[3]),
                1.0, 1e-6);
  }
}

// A battery monitor that goes silent: the HAL stops reporting the charge it last heard, rather
// than hold the graph's low-battery failsafe on an old figure for ever.
TEST(HalPx4Emulator, ASilentBatteryStatusIsReportedUnknown) {
  Rig rig({"--battery-for-s", "1"});
  ASSERT_TRUE(rig.spin_until(
      [&] { return rig.status && std::abs(rig.status->battery_remaining - 0.8) < 1e-6; }, 20s))
      << rig.logs();
  const auto known = Clock::now();
  ASSERT_TRUE(rig.spin_until([&] { return rig.status->battery_remaining < 0.0; }, 20s))
      << rig.logs();
  EXPECT_GE(Clock::now() - known, 3s) << "unknown before the silence had lasted";
  EXPECT_EQ(rig.status->battery_v, 0.0);
  EXPECT_NE(rig.hal->output().find("battery_status silent"), std::string::npos) << rig.logs();
}

// PX4 rebooted from the ground station (after a parameter change), its clock from zero again:
// the HAL hears it again, ready and with its imu on the graph clock, without a restart of its
// own. Without time sync PX4's stamps go back: before, the HAL refused every SensorCombined after
// the reboot as older than the last one. With it, they are the companion's realtime clock on
// either side of the reboot, and only the silence says PX4 was away.
void reboot_is_heard_again(bool timesync) {
  const std::vector<std::string> synct =
      timesync ? std::vector<std::string>{} : std::vector<std::string>{"--no-timesync"};
  std::vector<std::string> first = synct;
  first.insert(first.end(), {"--booted-s", "600"});
  Rig rig(first);
  // Mapped with the clock PX4 had before its reboot, an imu would go back by the lost uptime;
  // the switch from arrival to time sync moves a stamp back only by the link's delay, which a
  // loaded machine may make tens of ms.
  std::uint64_t newest = 0;
  int went_back = 0;
  auto order_sub = rig.node.subscribe(bus::topics::imu, [&](const msg::Imu& m) {
    if (m.hdr.stamp_ns + 500'000'000 < newest) ++went_back;
    newest = std::max(newest, m.hdr.stamp_ns);
  });
  ASSERT_TRUE(rig.spin_until([&] { return rig.status && rig.status->ready && rig.imu; }, 40s))
      << rig.logs();
  const std::uint64_t before = rig.imu->hdr.stamp_ns;
  // Away for longer than twice the status timeout, as a reboot is: up 5 s after its boot.
  ASSERT_NO_FATAL_FAILURE(rig.reboot_emulator(2500ms, synct));
  const std::uint64_t rebooted_at = runtime::monotonic_ns();
  ASSERT_GT(rebooted_at, before);
  // The rebooted PX4 heard none of the heartbeat sent before it, so the HAL says it is not ready
  // until PX4 has heard a second of it: an arm before would go to PX4 and be refused there.
  ASSERT_TRUE(rig.spin_until([&] { return rig.imu->hdr.stamp_ns > rebooted_at; }, 20s))
      << rig.logs();
  const auto imu_again = std::chrono::steady_clock::now();
  EXPECT_TRUE(rig.spin_until([&] { return rig.status->ready; }, 20s)) << rig.logs();
  EXPECT_GE(std::chrono::steady_clock::now() - imu_again, 800ms)
      << "ready before the rebooted PX4 heard a second of heartbeat\n"
      << rig.logs();
  rig.spin_for(200ms);
  // On the graph clock: within a second of now, not 600 s in the past, from the first on.
  EXPECT_LT(runtime::monotonic_ns() - rig.imu->hdr.stamp_ns, 1'000'000'000u);
  EXPECT_EQ(went_back, 0) << "imu stamps mapped with the clock PX4 had before its reboot";
  const std::string out = rig.hal->output();
  if (timesync) {
    EXPECT_NE(out.find("by PX4 TimesyncStatus"), std::string::npos) << rig.logs();
  } else {
    EXPECT_NE(out.find("PX4 restarted, its clock is learnt again"), std::string::npos)
        << rig.logs();
    EXPECT_EQ(out.find("by PX4 TimesyncStatus"), std::string::npos) << rig.logs();
  }
  ASSERT_NO_FATAL_FAILURE(rig.arm_when_ready());
}

TEST(HalPx4Emulator, APx4RebootIsHeardAgainWithoutARestartOfTheHal) {
  reboot_is_heard_again(/*timesync=*/true);
}

TEST(HalPx4Emulator, APx4RebootWithoutTimeSyncIsHeardAgainWithoutARestartOfTheHal) {
  reboot_is_heard_again(/*timesync=*/false);
}

// A pipeline that lags keeps answering, but samples ever further back. The HAL judges a command
// by the sample it answers, as omni-hal-sim does, so the fallback comes though commands keep
// arriving. Before, their arrival alone fed the deadline, and a backlogged companion flew on stale
// state for as long as the backlog lasted.
TEST(HalPx4Emulator, CommandsAnsweringAnOldSampleAreStaleThoughTheyKeepComing) {
  Rig rig;
  ASSERT_NO_FATAL_FAILURE(rig.arm_when_ready());
  rig.stream(300ms);
  rig.answering = rig.imu->hdr;
  const auto frozen = Clock::now();
  std::optional<Clock::time_point> land_at;
  ASSERT_TRUE(rig.spin_until(
      [&] {
        for (const auto& c : rig.commands) {
          if (c.command == Cmd::VEHICLE_CMD_NAV_LAND && c.at > frozen && !land_at) land_at = c.at;
        }
        return land_at.has_value();
      },
      5s))
      << "commands answering one old sample held the fallback off\n"
      << rig.logs();
  const double ms = std::chrono::duration<double, std::milli>(*land_at - frozen).count();
  EXPECT_LT(ms, kDeadlineMs + 50.0 + 500.0);
}

// Two hal-px4 processes (two vehicles' links on one companion computer) are told apart by their
// --name: each takes the commands addressed to it and answers under it, as hal-sim does.
TEST(HalPx4Emulator, ARenamedHalTakesTheCommandsForItsNameAndAnswersUnderIt) {
  Rig rig({}, "fastdds", kDeadlineMs, {"--name", "hal-px4-left"});
  rig.hal_name = "hal-px4-left";
  ASSERT_NO_FATAL_FAILURE(rig.ready_to_arm());
  rig.streaming = true;
  const std::uint64_t not_ours = rig.send(msg::CMD_ARM, 0.0, "hal-px4");
  rig.spin_for(1500ms);
  EXPECT_TRUE(std::none_of(rig.acks.begin(), rig.acks.end(),
                           [&](const msg::CommandAck& a) { return a.command_id == not_ours; }))
      << "an arm for another hal-px4 was answered\n"
      << rig.logs();
  EXPECT_FALSE(rig.status->armed);

  const auto ack = rig.arm();
  ASSERT_TRUE(ack) << rig.logs();
  EXPECT_EQ(ack->result, msg::ACK_ACCEPTED) << ack->reason.view() << "\n" << rig.logs();
  EXPECT_EQ(std::string(ack->responder.view()), "hal-px4-left");
}

// omnictl says a command again, unchanged, until its primary responder answers. To the HAL the
// repeat is the same arm: answered as the first was, and not sent to PX4 again. Before, it was a
// second arm, refused as busy while PX4 answered the first.
TEST(HalPx4Emulator, AnArmSaidAgainIsTheSameArm) {
  Rig rig;
  ASSERT_NO_FATAL_FAILURE(rig.ready_to_arm());
  rig.streaming = true;
  msg::Command arm{};
  std::optional<msg::CommandAck> ack;
  for (int attempt = 0; attempt < 5; ++attempt) {
    if (attempt > 0) rig.spin_for(500ms);
    arm = runtime::make_command(rig.next_id++, "px4-test", "hal-px4", msg::CMD_ARM);
    arm.hdr.stamp_ns = runtime::monotonic_ns();
    rig.command_pub.write(arm);
    rig.command_pub.write(arm);  // said again before PX4 can have answered the first
    ack = rig.final_ack(arm.command_id, 20s);
    ASSERT_TRUE(ack) << rig.logs();
    if (ack->reason.view().find("TEMPORARILY_REJECTED") == std::string_view::npos &&
        ack->reason.view().find("heartbeat has run") == std::string_view::npos)
      break;
  }
  ASSERT_EQ(ack->result, msg::ACK_ACCEPTED) << ack->reason.view() << "\n" << rig.logs();
  ASSERT_TRUE(rig.spin_until([&] { return rig.status->armed; }, 10s)) << rig.logs();
  const auto answers = [&] {
    std::vector<msg::CommandAck> out;
    for (const auto& a : rig.acks)
      if (a.command_id == arm.command_id) out.push_back(a);
    return out;
  };
  for (const auto& a : answers()) EXPECT_NE(a.result, msg::ACK_REJECTED) << a.reason.view();
  // Once armed, the same arm said again gets the final answer again, and PX4 hears nothing.
  const std::size_t answered = answers().size();
  const std::size_t sent_to_px4 = rig.commands.size();
  rig.command_pub.write(arm);
  ASSERT_TRUE(rig.spin_until([&] { return answers().size() > answered; }, 5s)) << rig.logs();
  EXPECT_EQ(answers().back(), *ack);
  rig.spin_for(300ms);
  EXPECT_EQ(rig.commands.size(), sent_to_px4) << "the repeat went to PX4";
  EXPECT_TRUE(rig.status->armed);
}

// PX4 runs an accepted actuator test until its timeout and overrides the output whenever it is
// disarmed, so a test still running at an arm would take its motor again at the disarm: the HAL
// refuses an arm until the test has timed out, and a kill releases the output.
TEST(HalPx4Emulator, AnArmWaitsForAnActuatorTestAndAKillReleasesIt) {
  Rig rig;
  ASSERT_NO_FATAL_FAILURE(rig.ready_to_arm());
  auto test_ack = rig.motor_test(3.0);
  ASSERT_TRUE(test_ack) << rig.logs();
  ASSERT_EQ(test_ack->result, msg::ACK_ACCEPTED) << test_ack->reason.view() << rig.logs();
  rig.streaming = true;
  auto arm = rig.command(msg::CMD_ARM, 10s);
  ASSERT_TRUE(arm) << rig.logs();
  EXPECT_EQ(arm->result, msg::ACK_REJECTED) << rig.logs();
  EXPECT_NE(arm->reason.view().find("actuator test"), std::string_view::npos) << arm->reason.view();
  EXPECT_FALSE(rig.status->armed);

  const auto kill = rig.command(msg::CMD_KILL, 10s);
  ASSERT_TRUE(kill) << rig.logs();
  EXPECT_EQ(kill->result, msg::ACK_ACCEPTED) << kill->reason.view();
  EXPECT_TRUE(rig.motor_test_released(1)) << rig.logs();

  // PX4 keeps one timeout for all the outputs under test: a long test on rotor 0, then a short
  // one on rotor 1, both end at the short one's end; then the arm is the HAL's to judge again.
  rig.streaming = false;
  test_ack = rig.motor_test(3.0, 0);
  ASSERT_TRUE(test_ack) << rig.logs();
  ASSERT_EQ(test_ack->result, msg::ACK_ACCEPTED) << test_ack->reason.view() << rig.logs();
  test_ack = rig.motor_test(0.3, 1);
  ASSERT_TRUE(test_ack) << rig.logs();
  ASSERT_EQ(test_ack->result, msg::ACK_ACCEPTED) << test_ack->reason.view() << rig.logs();
  rig.spin_for(600ms);
  rig.streaming = true;
  arm = rig.arm();
  ASSERT_TRUE(arm) << rig.logs();
  EXPECT_EQ(arm->result, msg::ACK_ACCEPTED) << arm->reason.view() << "\n" << rig.logs();
}

// The ack of an accepted test can be what is lost: the HAL then holds the test as running.
TEST(HalPx4Emulator, AnActuatorTestWhoseAckIsLostIsHeldAsRunning) {
  Rig rig({"--unanswered-actuator-test"});
  ASSERT_NO_FATAL_FAILURE(rig.ready_to_arm());
  const auto test_ack = rig.motor_test(3.0);
  ASSERT_TRUE(test_ack) << rig.logs();
  EXPECT_EQ(test_ack->result, msg::ACK_FAILED) << test_ack->reason.view();
  rig.streaming = true;
  const auto arm = rig.command(msg::CMD_ARM, 10s);
  ASSERT_TRUE(arm) << rig.logs();
  EXPECT_EQ(arm->result, msg::ACK_REJECTED) << rig.logs();
  EXPECT_NE(arm->reason.view().find("actuator test"), std::string_view::npos) << arm->reason.view();
  ASSERT_TRUE(rig.command(msg::CMD_KILL, 10s)) << rig.logs();
  EXPECT_TRUE(rig.motor_test_released(1)) << rig.logs();
}

// A malformed command is refused at the HAL's door and counted as a rejected input; judged, this
// arm would have gone on to PX4.
TEST(HalPx4Emulator, AMalformedCommandIsRefusedCountedAndNotSentToPx4) {
  Rig rig;
  std::optional<msg::Health> health;
  auto health_sub = rig.node.subscribe(bus::topics::health, [&](const msg::Health& h) {
    if (h.service.view() == "hal-px4") health = h;
  });
  ASSERT_TRUE(rig.spin_until([&] { return rig.status && rig.status->ready && health; }, 40s))
      << rig.logs();
  const std::size_t sent_before = rig.commands.size();
  // Refused with `why`, counted in health, and nothing sent to PX4.
  const auto refused_and_counted = [&](std::uint8_t kind, double param1, std::string_view why) {
    const std::uint64_t rejected_before = health->rejected_inputs;
    const auto ack = rig.command(kind, 20s, param1);
    ASSERT_TRUE(ack.has_value()) << rig.logs();
    EXPECT_EQ(ack->result, msg::ACK_REJECTED);
    EXPECT_EQ(ack->reason.view(), why);
    EXPECT_TRUE(rig.spin_until([&] { return health->rejected_inputs > rejected_before; }, 5s))
        << rig.logs();
    EXPECT_EQ(rig.commands.size(), sent_before) << "a vehicle_command went to PX4";
  };
  ASSERT_NO_FATAL_FAILURE(refused_and_counted(
      msg::CMD_ARM, std::numeric_limits<double>::quiet_NaN(), "a parameter is not finite"));
  EXPECT_FALSE(rig.status->armed);
  EXPECT_NE(rig.hal->output().find("refused: a parameter is not finite"), std::string::npos)
      << rig.logs();

  // Well formed, but asking for what cannot be (an actuator test of no duration): as bad an
  // input, counted the same way, and nothing goes to PX4.
  ASSERT_NO_FATAL_FAILURE(
      refused_and_counted(msg::CMD_ACTUATOR_TEST, 0.5, "duration must be in (0, 3] s"));
}

// An IMU that goes silent while PX4 still reports its status: the graph has no imu, so the HAL
// says it is not ready, its health is degraded, and it refuses an arm. Before, it stayed ready
// and OK, and would have armed a graph with nothing to estimate from.
TEST(HalPx4Emulator, ASilentSensorCombinedIsNotReadyAndRefusesTheArm) {
  Rig rig;
  std::optional<msg::Health> health;
  auto health_sub = rig.node.subscribe(bus::topics::health, [&](const msg::Health& h) {
    if (h.service.view() == "hal-px4") health = h;
  });
  ASSERT_TRUE(rig.spin_until([&] { return rig.status && rig.status->ready; }, 40s)) << rig.logs();
  ASSERT_TRUE(rig.spin_until([&] { return health && health->state == msg::SERVICE_OK; }, 10s))
      << rig.logs();
  rig.emulator->signal(SIGUSR2);  // the IMU lost; vehicle_status flows on
  ASSERT_TRUE(rig.spin_until([&] { return !rig.status->ready; }, 10s)) << rig.logs();
  EXPECT_TRUE(rig.status->link_ok) << "vehicle_status still flows";
  // A stall of the HAL's own is excused for an IMU that flows, not for one already lost.
  bool ready_again = false;
  auto ready_sub = rig.node.subscribe(bus::topics::hal_status, [&](const msg::HalStatus& s) {
    ready_again = ready_again || (s.hal_kind == msg::HAL_PX4 && s.ready);
  });
  rig.hal->signal(SIGSTOP);
  rig.spin_for(150ms);
  rig.hal->signal(SIGCONT);
  rig.spin_for(300ms);
  EXPECT_FALSE(ready_again) << "a stall of the HAL took the lost IMU for found\n" << rig.logs();
  EXPECT_NE(rig.hal->output().find("hal-px4 stood still: "), std::string::npos)
      << "the stall was not seen\n"
      << rig.logs();
  // One refusal is the answer here, so command() rather than arm(), which tries again.
  const auto ack = rig.command(msg::CMD_ARM, 20s);
  ASSERT_TRUE(ack.has_value()) << rig.logs();
  EXPECT_EQ(ack->result, msg::ACK_REJECTED) << ack->reason.view();
  EXPECT_NE(ack->reason.view().find("sensor_combined"), std::string_view::npos)
      << ack->reason.view();
  EXPECT_FALSE(rig.status->armed);
  EXPECT_TRUE(rig.spin_until(
      [&] {
        return health->state == msg::SERVICE_DEGRADED &&
               health->detail.view().find("no sensor_combined") != std::string_view::npos;
      },
      10s))
      << health->detail.view() << "\n"
      << rig.logs();
  EXPECT_NE(rig.hal->output().find("sensor_combined silent"), std::string::npos) << rig.logs();
  rig.emulator->signal(SIGUSR2);  // the IMU back
  EXPECT_TRUE(
      rig.spin_until([&] { return rig.status->ready && health->state == msg::SERVICE_OK; }, 10s))
      << rig.logs();
  EXPECT_NE(rig.hal->output().find("sensor_combined flows"), std::string::npos) << rig.logs();
}

TEST(HalPx4Emulator, AStallOfTheHalItselfIsNotAFallback) {
  // A stall longer than the deadline, and short of twice it by more than a loaded machine's
  // wake-up (the excuse is one deadline), and of PX4's 1 s offboard loss.
  constexpr int kStallDeadlineMs = 500;
  Rig rig({}, "fastdds", kStallDeadlineMs);
  std::string health_detail;
  auto health_sub = rig.node.subscribe(bus::topics::health, [&](const msg::Health& h) {
    if (h.service.view() == "hal-px4") health_detail = std::string(h.detail.view());
  });
  ASSERT_NO_FATAL_FAILURE(rig.arm_when_ready());
  rig.stream(300ms);
  rig.commands.clear();
  // The HAL's process is not run while the graph keeps commanding: the stall is the HAL's
  // own, so no fallback, whether its timer or its reader runs first afterwards
  // (offboard_link_test has both orders over data time).
  rig.hal->signal(SIGSTOP);
  rig.stream(std::chrono::milliseconds(kStallDeadlineMs + 150));
  rig.hal->signal(SIGCONT);
  rig.stream(600ms);
  for (const auto& c : rig.commands) {
    EXPECT_NE(c.command, Cmd::VEHICLE_CMD_NAV_LAND) << "a fallback for the HAL's own stall\n"
                                                    << rig.logs();
  }
  ASSERT_TRUE(rig.status);
  EXPECT_EQ(rig.status->failsafe, msg::FAILSAFE_NONE) << rig.logs();
  EXPECT_TRUE(rig.status->armed);
  EXPECT_NE(rig.hal->output().find("hal-px4 stood still: "), std::string::npos)
      << "the stall was not seen\n"
      << rig.logs();
  // The samples PX4 sent meanwhile were waiting in the HAL's own reader.
  EXPECT_EQ(rig.hal->output().find("sensor_combined silent"), std::string::npos) << rig.logs();
  EXPECT_TRUE(
      rig.spin_until([&] { return health_detail.find(" stalled ") != std::string::npos; }, 3000ms))
      << "health detail: " << health_detail;
}

TEST(HalPx4Emulator, EmulatorEnforcesPx4OffboardRules) {
  // No HAL: the test plays it, to pin the emulator's rules that the HAL's
  // tests rely on.
  bus::Node node("px4-rules", test_node_options());
  hal_px4::Px4Topics topics("");
  Process emulator(base_args(OMNI_BIN_PX4_EMULATOR));
  auto hb = node.publish(topics.offboard_control_mode);
  auto vc = node.publish(topics.vehicle_command);
  std::vector<px4::VehicleCommandAck_> acks;
  auto sub = node.subscribe(topics.vehicle_command_ack,
                            [&](const px4::VehicleCommandAck_& a) { acks.push_back(a); });
  ASSERT_TRUE(spin_until([&] { return vc.matched() > 0 && hb.matched() > 0 && sub.matched() > 0; },
                         30s, node))
      << emulator.output();
  const auto beat = [&](std::chrono::milliseconds d) {
    const auto end = Clock::now() + d;
    while (Clock::now() < end) {
      px4::OffboardControlMode_ m{};
      m.direct_actuator = true;
      hb.write(m);
      spin_for(50ms, node);
    }
  };
  const auto command = [&](std::uint32_t cmd, float p1, float p2) {
    acks.clear();
    px4::VehicleCommand_ c{};
    c.command = cmd;
    c.param1 = p1;
    c.param2 = p2;
    c.target_system = 1;
    c.target_component = 1;
    c.from_external = true;
    std::optional<std::uint8_t> result;
    spin_until(
        [&] {
          if (!result) vc.write(c);
          for (const auto& a : acks) {
            if (a.command == cmd) result = a.result;
          }
          if (!result) spin_for(100ms, node);
          return result.has_value();
        },
        10s, node);
    return result;
  };
  beat(300ms);
  EXPECT_EQ(command(Cmd::VEHICLE_CMD_DO_SET_MODE, 1.f, 6.f),
            AckC::VEHICLE_CMD_RESULT_TEMPORARILY_REJECTED)
      << "offboard after less than 1 s of heartbeat";
  EXPECT_EQ(command(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, 1.f, 0.f),
            AckC::VEHICLE_CMD_RESULT_DENIED)
      << "arming outside offboard";
  beat(1200ms);
  EXPECT_EQ(command(Cmd::VEHICLE_CMD_DO_SET_MODE, 1.f, 6.f), AckC::VEHICLE_CMD_RESULT_ACCEPTED);
  EXPECT_EQ(command(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, 1.f, 0.f),
            AckC::VEHICLE_CMD_RESULT_ACCEPTED);
}

TEST(HalPx4Emulator, RefusesAPx4WhoseLayoutIsNot116) {
  Rig rig({"--garble"});
  ASSERT_TRUE(rig.spin_until([&] { return rig.status.has_value(); }, 30s)) << rig.logs();
  rig.spin_for(2s);
  EXPECT_FALSE(rig.status->ready);
  const auto ack = rig.command(msg::CMD_ARM, 10s);
  ASSERT_TRUE(ack) << rig.logs();
  EXPECT_EQ(ack->result, msg::ACK_REJECTED);
  EXPECT_NE(ack->reason.view().find("1.16"), std::string_view::npos) << ack->reason.view();
  for (const auto& c : rig.commands) ADD_FAILURE() << "sent PX4 command " << c.command;
}

}  // namespace
}  // namespace omni::test

namespace omni::test {
namespace {

TEST(HalPx4Flags, BadConfigIsAClearError) {
  auto bad_vehicle = base_args(OMNI_BIN_HAL_PX4);
  bad_vehicle.insert(bad_vehicle.end(), {"--vehicle", "/nonexistent/vehicle.yaml"});
  const auto r = run(bad_vehicle, std::chrono::seconds(30));
  ASSERT_TRUE(r.exit_code);
  EXPECT_EQ(*r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("vehicle.yaml"), std::string::npos) << r.output;

  auto bad_flag = base_args(OMNI_BIN_HAL_PX4);
  bad_flag.insert(bad_flag.end(), {"--stale-fallback", "hover"});
  const auto f = run(bad_flag, std::chrono::seconds(30));
  ASSERT_TRUE(f.exit_code);
  EXPECT_EQ(*f.exit_code, 2) << f.output;
  EXPECT_NE(f.output.find("stale-fallback"), std::string::npos) << f.output;

  // --check judges the same and exits without joining the bus: 0 on good flags, 2 on a bad
  // vehicle, or on --lockstep without the lockstep QoS.
  auto check = base_args(OMNI_BIN_HAL_PX4);
  check.push_back("--check");
  const auto good = run(check, std::chrono::seconds(30));
  EXPECT_EQ(good.exit_code.value_or(-1), 0) << good.output;
  EXPECT_NE(good.output.find("omni-hal-px4: check passed"), std::string::npos) << good.output;
  bad_vehicle.push_back("--check");
  EXPECT_EQ(run(bad_vehicle, std::chrono::seconds(30)).exit_code.value_or(-1), 2);
  check.push_back("--lockstep");
  const auto unpaired = run(check, std::chrono::seconds(30));
  EXPECT_EQ(unpaired.exit_code.value_or(-1), 2) << unpaired.output;
  EXPECT_NE(unpaired.output.find("--lockstep needs --qos-profile lockstep"), std::string::npos)
      << unpaired.output;
}

// The mocap limits come from the estimator's own config file, judged as the estimator judges it.
TEST(HalPx4Flags, EstimatorConfigGivesTheMocapLimits) {
  const std::string dir = ::testing::TempDir() + "/hal-px4-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string wide = dir + "/wide.yaml", bad = dir + "/bad.yaml";
  { std::ofstream(wide) << "limits: {max_position_m: 3000, quaternion_norm_tolerance: 0.01}\n"; }
  { std::ofstream(bad) << "limits: {quaternion_norm_tolerance: -0.1}\n"; }

  auto good = base_args(OMNI_BIN_HAL_PX4);
  good.insert(good.end(), {"--estimator-config", wide, "--check"});
  const auto g = run(good, std::chrono::seconds(30));
  EXPECT_EQ(g.exit_code.value_or(-1), 0) << g.output;

  auto refused = base_args(OMNI_BIN_HAL_PX4);
  refused.insert(refused.end(), {"--estimator-config", bad, "--check"});
  const auto r = run(refused, std::chrono::seconds(30));
  EXPECT_EQ(r.exit_code.value_or(-1), 2) << r.output;
  EXPECT_NE(r.output.find("limits.quaternion_norm_tolerance"), std::string::npos) << r.output;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace omni::test
