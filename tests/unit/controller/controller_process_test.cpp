// omni-controller as a process in lockstep, with this test standing in for the estimator and the
// allocator. The controller reads vehicle_state and allocator_status best effort
// (bus::qos::kLockstepChain); a lost status must not stall the step it pairs with.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <map>
#include <vector>

#include "domain_lease.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/msg/stamp_rules.hpp"
#include "process.hpp"
#include "stand_in_node.hpp"
#include "wait.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

constexpr std::uint32_t kClock = 42;
constexpr std::uint64_t kMs = 1'000'000;
constexpr std::uint64_t kSteps = 40;
constexpr std::uint64_t kLostAt = 20;  // the status answering this step's wrench is lost once

msg::VehicleState state(std::uint64_t k) {
  msg::VehicleState s{};
  s.hdr = {k * kMs, k * kMs, k, kClock};
  s.status = msg::ESTIMATE_OK;
  s.attitude_wxyz = {1.0, 0.0, 0.0, 0.0};
  return s;
}

class ControllerProcess : public ::testing::TestWithParam<const char*> {};

TEST_P(ControllerProcess, ALostAllocatorStatusIsSaidAgainWhenTheStepIs) {
  Process ctl(lockstep_service(OMNI_BIN_CONTROLLER, GetParam()));
  bus::Node node("controller-test", stand_in_options(GetParam()));
  auto state_pub = node.publish(bus::topics::vehicle_state);
  auto status_pub = node.publish(bus::topics::allocator_status);

  // The allocator's part: one status per new wrench, the same status again for a wrench said
  // again, except that the first status for kLostAt's wrench never arrives.
  std::map<std::uint64_t, std::vector<msg::WrenchSetpoint>> wrenches;  // by origin
  std::map<std::uint64_t, std::uint64_t> status_seq;                   // by origin
  std::uint64_t seq = 0;
  bool lost = false;
  const bus::Subscription wrench_sub =
      node.subscribe(bus::topics::wrench_setpoint, [&](const msg::WrenchSetpoint& w) {
        const std::uint64_t origin = w.hdr.origin_ns;
        const bool again = !wrenches[origin].empty();
        wrenches[origin].push_back(w);
        if (!again) status_seq[origin] = ++seq;
        if (origin == kLostAt * kMs && !lost) {
          lost = true;
          return;
        }
        msg::AllocatorStatus a{};
        a.hdr = {w.hdr.stamp_ns, origin, status_seq[origin], kClock};
        a.allocator.assign("pseudo_inverse");
        a.rotor_count = 4;
        status_pub.write(a);
      });
  ASSERT_TRUE(spin_until(
      [&] {
        return state_pub.matched() > 0 && status_pub.matched() > 0 && wrench_sub.matched() > 0;
      },
      20s, node))
      << ctl.output();

  // The HAL's and the estimator's part: each state said again every 10 ms until answered.
  for (std::uint64_t k = 1; k <= kSteps; ++k) {
    const msg::VehicleState s = state(k);
    bool answered = false;
    for (int said = 0; said < 500 && !answered; ++said) {
      state_pub.write(s);
      answered = spin_until([&] { return !wrenches[k * kMs].empty(); }, 10ms, node);
    }
    ASSERT_TRUE(answered) << "no wrench for step " << k << "\n" << ctl.output();
  }
  ASSERT_TRUE(lost);
  // The next step's state waited for the lost status; said again, it brought the wrench before
  // it again, which the allocator answers with that status, and then the step ran.
  EXPECT_GE(wrenches[kLostAt * kMs].size(), 2u);
  const msg::WrenchSetpoint& first = wrenches[kLostAt * kMs].front();
  for (const auto& w : wrenches[kLostAt * kMs]) EXPECT_TRUE(msg::same_sample(w.hdr, first.hdr));
  const msg::WrenchSetpoint& next = wrenches[(kLostAt + 1) * kMs].front();
  EXPECT_EQ(next.allocator_status_seq, status_seq[kLostAt * kMs])
      << "the step paired with another status than the one it waited for";
  // Every other step was answered once, in order, each paired with its predecessor's status.
  for (std::uint64_t k = 2; k <= kSteps; ++k) {
    if (k != kLostAt + 1) {
      EXPECT_EQ(wrenches[k * kMs].front().allocator_status_seq, status_seq[(k - 1) * kMs]) << k;
    }
  }
  ctl.signal(SIGTERM);
  const auto rc = ctl.wait(20s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 0) << ctl.output();
}

INSTANTIATE_TEST_SUITE_P(Backends, ControllerProcess, ::testing::Values("fastdds", "cyclonedds"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace omni::test
