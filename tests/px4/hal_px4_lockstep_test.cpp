// omni-hal-px4 in lockstep against the PX4 emulator, as real processes: the pipeline reads the
// imu best effort (bus::qos::kLockstepChain), so the HAL says an unanswered imu again until it
// is answered, and passes an answer said again to PX4 only once. A stand-in for the pipeline
// answers every imu twice and never hears one of them the first time.
#include <gtest/gtest.h>

#include <map>
#include <optional>
#include <vector>

#include "domain_lease.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/hal_px4/px4_topics.hpp"
#include "process.hpp"
#include "stand_in_node.hpp"
#include "wait.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;
namespace px4 = px4_msgs::msg::dds_;

// Long enough that a step the emulator stops waiting for shows as a stall of seconds, and as
// a missed step, rather than as a step that went on.
constexpr const char* kStepTimeoutMs = "5000";
constexpr std::uint64_t kLostSeq = 150;
constexpr std::uint64_t kStepsAfter = 200;

struct StandIn {
  explicit StandIn(const std::string& backend) : node("px4-lockstep-test", options(backend)) {
    subs.push_back(node.subscribe(bus::topics::imu, [this](const msg::Imu& m) { on_imu(m); }));
    subs.push_back(node.subscribe(bus::topics::hal_status, [this](const msg::HalStatus& s) {
      if (s.hal_kind == msg::HAL_PX4) status = s;
    }));
    subs.push_back(node.subscribe(topics.actuator_motors, [this](const px4::ActuatorMotors_& m) {
      ++motors_for_step[m.timestamp_sample];
    }));
  }

  // Callbacks on the test's own thread, which also reads what they record.
  static bus::NodeOptions options(const std::string& backend) {
    bus::NodeOptions o = stand_in_options(backend);
    o.inline_dispatch = false;
    return o;
  }

  void on_imu(const msg::Imu& m) {
    std::vector<msg::Imu>& heard = imus[m.hdr.seq];
    heard.push_back(m);
    if (m.hdr.seq == kLostSeq && heard.size() == 1) return;  // lost on its way here
    msg::ActuatorCommand c{};
    c.hdr = m.hdr;
    c.rotor_count = 4;
    // The allocator answers a repeated wrench with its first answer: the same sample again.
    cmd_pub.write(c);
    cmd_pub.write(c);
    if (heard.size() == 1) ++answered;
  }

  bus::Node node;
  hal_px4::Px4Topics topics{""};
  bus::Publisher<msg::ActuatorCommand> cmd_pub = node.publish(bus::topics::actuator_command);
  std::vector<bus::Subscription> subs;
  std::map<std::uint64_t, std::vector<msg::Imu>> imus;
  std::map<std::uint64_t, int> motors_for_step;
  std::optional<msg::HalStatus> status;
  std::uint64_t answered = 0;
};

class HalPx4Lockstep : public ::testing::TestWithParam<const char*> {};

TEST_P(HalPx4Lockstep, AnImuNeverHeardIsSaidAgainAndAnAnswerSaidAgainReachesPx4Once) {
  StandIn p(GetParam());
  // The emulator stays on Fast DDS, as PX4's agent is; the HAL takes the parameter.
  std::vector<std::string> em = lockstep_service(OMNI_BIN_PX4_EMULATOR, "fastdds");
  em.insert(em.end(), {"--lockstep", "--step-timeout-ms", kStepTimeoutMs});
  std::vector<std::string> hal = lockstep_service(OMNI_BIN_HAL_PX4, GetParam());
  hal.push_back("--lockstep");
  Process hal_px4(hal);
  Process emulator(em);
  const auto logs = [&] {
    return "---- emulator\n" + emulator.output() + "---- hal-px4\n" + hal_px4.output();
  };
  ASSERT_TRUE(spin_until([&] { return p.answered >= kLostSeq + kStepsAfter; }, 60s, p.node))
      << "answered " << p.answered << "\n"
      << logs();
  spin_for(200ms, p.node);

  const std::vector<msg::Imu>& lost = p.imus[kLostSeq];
  RecordProperty("heard_lost_imu", std::to_string(lost.size()));
  ASSERT_GE(lost.size(), 2u) << "the imu never heard was not said again\n" << logs();
  for (const msg::Imu& again : lost) {
    EXPECT_EQ(again.hdr.stamp_ns, lost[0].hdr.stamp_ns);
    EXPECT_EQ(again.gyro_frd_rad_s, lost[0].gyro_frd_rad_s);
    EXPECT_EQ(again.accel_frd_m_s2, lost[0].accel_frd_m_s2);
  }
  // The step went on once answered: every imu after it, none skipped by the step timeout.
  for (std::uint64_t seq = kLostSeq; seq <= kLostSeq + kStepsAfter; ++seq) {
    ASSERT_TRUE(p.imus.contains(seq)) << "imu " << seq << " never came\n" << logs();
  }
  ASSERT_TRUE(p.status.has_value()) << logs();
  EXPECT_EQ(p.status->missed_steps, 0u) << logs();
  EXPECT_EQ(p.status->rejected_commands, 0u) << logs();

  // Every step was answered twice by the stand-in and reached PX4 once.
  std::size_t twice = 0;
  std::uint64_t first_twice = 0;
  for (const auto& [stamp, count] : p.motors_for_step) {
    if (count == 1) continue;
    if (twice++ == 0) first_twice = stamp;
  }
  EXPECT_EQ(twice, 0u) << "steps whose answer reached PX4 more than once, the first at "
                       << "SensorCombined " << first_twice;
  const auto steps_seen = p.motors_for_step.size();
  EXPECT_GE(steps_seen, kStepsAfter) << logs();
}

INSTANTIATE_TEST_SUITE_P(Backends, HalPx4Lockstep, ::testing::Values("fastdds", "cyclonedds"));

}  // namespace
}  // namespace omni::test
