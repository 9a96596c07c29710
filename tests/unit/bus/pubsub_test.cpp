// Publish/subscribe through lib/bus on each backend, with the QoS of the
// topic declarations.
#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include "domain_lease.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "wait.hpp"

namespace omni::bus {
namespace {

using namespace std::chrono_literals;

class PubSub : public ::testing::TestWithParam<Backend> {
 protected:
  NodeOptions options(QosProfile profile = QosProfile::kRealtime) const {
    NodeOptions o;
    o.backend = GetParam();
    o.domain = test::test_domain();
    o.profile = profile;
    return o;
  }
};

TEST_P(PubSub, ASampleArrivesWithEveryField) {
  Node a("a", options());
  Node b("b", options());
  auto pub = a.publish(topics::imu);
  std::vector<msg::Imu> got;
  auto sub = b.subscribe(topics::imu, [&](const msg::Imu& m) { got.push_back(m); });
  ASSERT_TRUE(test::spin_until([&] { return pub.matched() == 1 && sub.matched() == 1; }, 10s, b));

  msg::Imu m;
  m.hdr = {123456789, 123456000, 7, 3};
  m.gyro_frd_rad_s = {0.1, -0.2, 0.3};
  m.accel_frd_m_s2 = {0.5, -0.25, -9.81};
  m.mocap_seq = 42;
  // Best effort: repeat until one gets through.
  ASSERT_TRUE(test::spin_until([&] { return pub.write(m), !got.empty(); }, 5s, b));
  EXPECT_EQ(got.front(), m);
}

// A lockstep stream read reliably (the mocap poses; a step's own hops are read best effort and
// repaired by the HAL, see qos_test.cpp).
TEST_P(PubSub, LockstepProfileDeliversEverySampleInOrder) {
  Node a("a", options(QosProfile::kLockstep));
  Node b("b", options(QosProfile::kLockstep));
  auto pub = a.publish(topics::mocap_pose);
  std::vector<std::uint64_t> seqs;
  auto sub =
      b.subscribe(topics::mocap_pose, [&](const msg::MocapPose& m) { seqs.push_back(m.hdr.seq); });
  ASSERT_TRUE(test::spin_until([&] { return pub.matched() == 1 && sub.matched() == 1; }, 10s, b));
  constexpr int kCount = 2000;
  for (int i = 1; i <= kCount; ++i) {
    msg::MocapPose m;
    m.hdr.seq = static_cast<std::uint64_t>(i);
    ASSERT_TRUE(pub.write(m));
    if (i % 32 == 0) b.spin_once(0ms);  // keep the reader's queue from filling
  }
  ASSERT_TRUE(test::spin_until([&] { return seqs.size() >= kCount; }, 10s, b));
  ASSERT_EQ(seqs.size(), static_cast<std::size_t>(kCount));
  for (int i = 0; i < kCount; ++i) ASSERT_EQ(seqs[static_cast<std::size_t>(i)], i + 1u);
}

TEST_P(PubSub, RealtimeProfileKeepsOnlyTheNewestStreamSample) {
  Node a("a", options());
  Node b("b", options());
  auto pub = a.publish(topics::vehicle_state);
  std::vector<std::uint64_t> seqs;
  auto sub = b.subscribe(topics::vehicle_state,
                         [&](const msg::VehicleState& m) { seqs.push_back(m.hdr.seq); });
  ASSERT_TRUE(test::spin_until([&] { return pub.matched() == 1 && sub.matched() == 1; }, 10s, b));
  // Without spinning, keep-last 1 on the reader leaves the newest only.
  for (std::uint64_t i = 1; i <= 50; ++i) {
    msg::VehicleState m;
    m.hdr.seq = i;
    pub.write(m);
  }
  std::this_thread::sleep_for(200ms);
  b.spin_once(0ms);
  ASSERT_FALSE(seqs.empty());
  EXPECT_LE(seqs.size(), 2u);
  EXPECT_EQ(seqs.back(), 50u);
}

TEST_P(PubSub, ALateJoinerSeesLatchedHealthAtOnce) {
  Node a("a", options());
  auto pub = a.publish(topics::health);
  msg::Health h;
  h.service.assign("late-joiner-test");
  h.state = msg::SERVICE_OK;
  pub.write(h);
  Node b("b", options());
  std::vector<msg::Health> got;
  auto sub = b.subscribe(topics::health, [&](const msg::Health& m) { got.push_back(m); });
  ASSERT_TRUE(test::spin_until([&] { return !got.empty(); }, 10s, b));
  EXPECT_EQ(got.front().service, std::string_view("late-joiner-test"));
  EXPECT_EQ(sub.received(), 1u);
}

// A lockstep writer offers its history to late joiners; a pipeline stage must not be handed
// old samples, a recorder (late_joiner_history) takes them (docs/ARCHITECTURE.md, "Late
// joiners").
TEST_P(PubSub, OnlyARecorderIsSentALockstepStreamsPastSamples) {
  Node a("a", options(QosProfile::kLockstep));
  auto pub = a.publish(topics::mocap_pose);
  for (std::uint64_t i = 1; i <= 10; ++i) {
    msg::MocapPose m;
    m.hdr.seq = i;
    ASSERT_TRUE(pub.write(m));
  }
  Node stage("stage", options(QosProfile::kLockstep));
  NodeOptions ro = options(QosProfile::kLockstep);
  ro.late_joiner_history = true;
  Node recorder("recorder", ro);
  std::vector<std::uint64_t> stage_got;
  std::vector<std::uint64_t> recorder_got;
  auto s1 = stage.subscribe(topics::mocap_pose,
                            [&](const msg::MocapPose& m) { stage_got.push_back(m.hdr.seq); });
  auto s2 = recorder.subscribe(topics::mocap_pose,
                               [&](const msg::MocapPose& m) { recorder_got.push_back(m.hdr.seq); });
  // Both sides of each match: a sample written before the writer saw the stage is not sent it.
  ASSERT_TRUE(test::spin_until(
      [&] { return s1.matched() == 1 && s2.matched() == 1 && pub.matched() == 2; }, 10s, stage));
  ASSERT_TRUE(test::spin_until([&] { return !recorder_got.empty() && recorder_got.back() == 10; },
                               10s, recorder));
  EXPECT_EQ(recorder_got, (std::vector<std::uint64_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}))
      << "the recorder is sent the whole history, not its newest sample";
  // Long enough for the history to have reached the stage too, had it been sent.
  test::spin_for(500ms, stage);
  EXPECT_TRUE(stage_got.empty()) << stage_got.size() << " old samples reached a pipeline stage";
  msg::MocapPose next;
  next.hdr.seq = 11;
  ASSERT_TRUE(pub.write(next));
  ASSERT_TRUE(test::spin_until([&] { return !stage_got.empty(); }, 10s, stage));
  EXPECT_EQ(stage_got, (std::vector<std::uint64_t>{11}));
}

TEST_P(PubSub, AForeignIncompatibleQosIsCountedOnBothSides) {
  // Inside the project both ends take QoS from one declaration; a foreign
  // participant can still disagree. Emulate one with a second declaration.
  constexpr Topic<msg::Command> wants_reliable{"qos_clash", qos::kCommand, qos::kCommand};
  constexpr Topic<msg::Command> offers_best_effort{"qos_clash", qos::kStream, qos::kStream};
  Node a("a", options());
  Node b("b", options());
  auto pub = a.publish(offers_best_effort);
  auto sub = b.subscribe(wants_reliable, [](const msg::Command&) {});
  ASSERT_TRUE(test::spin_until(
      [&] { return a.events().incompatible_qos > 0 && b.events().incompatible_qos > 0; }, 10s, b));
  EXPECT_EQ(sub.matched(), 0);
}

TEST_P(PubSub, AMissedDeadlineIsCounted) {
  constexpr Qos kWithDeadline{
      Reliability::kReliable, Durability::kVolatile, 1, 0, std::chrono::milliseconds(20), {}};
  constexpr Topic<msg::Imu> topic{"deadline_test", kWithDeadline, kWithDeadline};
  Node a("a", options());
  Node b("b", options());
  auto pub = a.publish(topic);
  auto sub = b.subscribe(topic, [](const msg::Imu&) {});
  ASSERT_TRUE(test::spin_until([&] { return pub.matched() == 1 && sub.matched() == 1; }, 10s, b));
  pub.write(msg::Imu{});
  ASSERT_TRUE(test::spin_until([&] { return b.events().deadline_missed > 0; }, 5s, b));
}

TEST_P(PubSub, CallbacksRunOnlyInsideSpin) {
  Node a("a", options(QosProfile::kLockstep));
  Node b("b", options(QosProfile::kLockstep));
  auto pub = a.publish(topics::command);
  int calls = 0;
  auto sub = b.subscribe(topics::command, [&](const msg::Command&) { ++calls; });
  ASSERT_TRUE(test::spin_until([&] { return pub.matched() == 1 && sub.matched() == 1; }, 10s, b));
  for (int i = 0; i < 5; ++i) pub.write(msg::Command{});
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(calls, 0) << "a callback ran on a DDS thread";
  // Reliable commands may still be on their way on a loaded machine; once spun, all are heard.
  ASSERT_TRUE(test::spin_until([&] { return calls == 5; }, 10s, b)) << calls << " of 5 heard";
}

INSTANTIATE_TEST_SUITE_P(Backends, PubSub,
                         ::testing::Values(Backend::kFastDds, Backend::kCycloneDds),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace omni::bus
