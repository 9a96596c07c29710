// omni-allocator as a process on real DDS: start-up flags, one command per wrench carrying its
// origin, and the live swap by command with its acks.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <vector>

#include "domain_lease.hpp"
#include "omni/allocator/allocator_pipeline.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "process.hpp"
#include "stand_in_node.hpp"
#include "wait.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> service_args(std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {OMNI_BIN_ALLOCATOR, "--domain", std::to_string(test_domain()),
                                "--dds", "fastdds"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

TEST(AllocatorService, AnUnknownStartUpAllocatorIsABadConfig) {
  const RunResult r = run(service_args({"--allocator", "magic"}), 60s);
  ASSERT_TRUE(r.exit_code.has_value()) << r.output;
  EXPECT_EQ(*r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--allocator"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pseudo_inverse, constrained, conventional"), std::string::npos)
      << r.output;
}

TEST(AllocatorService, AllocatesAndSwapsLiveByCommand) {
  Process service(service_args({"--allocator", "pseudo_inverse", "--config",
                                std::string(OMNI_SOURCE_DIR) + "/deploy/allocator.yaml"}));
  bus::Node node("allocator-test", test_node_options());
  auto wrench_pub = node.publish(bus::topics::wrench_setpoint);
  auto command_pub = node.publish(bus::topics::command);
  std::vector<msg::ActuatorCommand> commands;
  std::vector<msg::AllocatorStatus> statuses;
  std::vector<msg::CommandAck> acks;
  auto s1 = node.subscribe(bus::topics::actuator_command,
                           [&](const msg::ActuatorCommand& c) { commands.push_back(c); });
  auto s2 = node.subscribe(bus::topics::allocator_status,
                           [&](const msg::AllocatorStatus& s) { statuses.push_back(s); });
  auto s3 = node.subscribe(bus::topics::command_ack, [&](const msg::CommandAck& a) {
    if (a.responder == "allocator") acks.push_back(a);
  });

  std::uint64_t k = 0;
  const auto send_wrench = [&] {
    ++k;
    msg::WrenchSetpoint w;
    w.hdr = {k * 4'000'000, 555'000'000 + k, k, 3};
    w.force_frd_n[2] = -2.045 * 9.80665;
    w.control_mode = msg::CONTROL_MODE_OMNI;
    w.status = msg::WRENCH_ACTIVE;
    w.armed = true;
    wrench_pub.write(w);
  };
  const auto answered_with = [&](const char* allocator) {
    for (const auto& c : commands) {
      if (c.allocator == allocator && c.hdr.origin_ns > 555'000'000) return true;
    }
    return false;
  };
  ASSERT_TRUE(spin_until(
      [&] {
        send_wrench();
        // Each topic matches on its own: wait for every one this test relies on, so the
        // first command is not taken as proof that no status is published.
        return answered_with("pseudo_inverse") && !statuses.empty() && command_pub.matched() > 0 &&
               s3.matched() > 0;
      },
      30s, node))
      << service.output();
  for (const auto& c : commands) {
    ASSERT_TRUE(c.armed);
    EXPECT_EQ(c.rotor_count, 4);
    EXPECT_EQ(c.hdr.clock_id, 3u);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(c.thrust_n[i], 2.045 * 9.80665 / 4, 1e-9);
  }

  const auto swap = [&](const char* name, std::uint64_t id) -> std::optional<msg::CommandAck> {
    msg::Command cmd;
    cmd.command_id = id;
    cmd.sender.assign("allocator-test");
    cmd.target.assign("allocator");
    cmd.kind = msg::CMD_SET_ALLOCATOR;
    cmd.text.assign(name);
    // The first answer is the one judged: every endpoint has matched by now, so a repeat
    // goes out only for a command that was lost, not for one that was answered.
    std::optional<msg::CommandAck> ack;
    say_until_answered(
        [&] { command_pub.write(cmd); },
        [&] {
          for (const auto& a : acks) {
            if (a.command_id == id && !ack) ack = a;
          }
          return ack.has_value();
        },
        [&](auto pred, std::chrono::milliseconds each) { return spin_until(pred, each, node); },
        500ms, 20s);
    return ack;
  };
  const auto unknown = swap("nonesuch", 1);
  ASSERT_TRUE(unknown) << service.output();
  EXPECT_EQ(unknown->result, msg::ACK_REJECTED);
  EXPECT_NE(unknown->reason.view().find("pseudo_inverse, constrained, conventional"),
            std::string::npos)
      << unknown->reason.view();
  const auto wrong_mode = swap("conventional", 2);
  ASSERT_TRUE(wrong_mode);
  EXPECT_EQ(wrong_mode->result, msg::ACK_REJECTED);

  const auto accepted = swap("constrained", 3);
  ASSERT_TRUE(accepted) << service.output();
  EXPECT_EQ(accepted->result, msg::ACK_ACCEPTED) << accepted->reason.view();
  ASSERT_TRUE(spin_until(
      [&] {
        send_wrench();
        return answered_with("constrained");
      },
      30s, node))
      << service.output();
}

// A controller that only sends garbage while armed: the service answers the first 50 with the
// held command, then publishes nothing (so the HAL's watchdog lands the vehicle) until a good
// wrench comes.
TEST(AllocatorService, ARunOfBadWrenchesGoesUnansweredUntilAGoodOne) {
  Process service(service_args({}));
  bus::Node node("allocator-test", test_node_options());
  auto wrench_pub = node.publish(bus::topics::wrench_setpoint);
  std::vector<msg::ActuatorCommand> commands;
  std::size_t statuses = 0;
  auto s1 = node.subscribe(bus::topics::actuator_command,
                           [&](const msg::ActuatorCommand& c) { commands.push_back(c); });
  auto s2 = node.subscribe(bus::topics::allocator_status,
                           [&](const msg::AllocatorStatus&) { ++statuses; });
  std::uint64_t k = 0;
  const auto send_wrench = [&](bool good) {
    ++k;
    msg::WrenchSetpoint w;
    w.hdr = {k * 1'000'000, k, k, 3};
    w.force_frd_n[2] = good ? -2.045 * 9.80665 : std::nan("");
    w.control_mode = msg::CONTROL_MODE_OMNI;
    w.status = msg::WRENCH_ACTIVE;
    w.armed = true;
    wrench_pub.write(w);
  };
  ASSERT_TRUE(spin_until(
      [&] {
        send_wrench(true);
        return !commands.empty() && commands.back().armed && statuses > 0;
      },
      30s, node))
      << service.output();
  const std::uint64_t first_bad = k + 1;
  constexpr int kHold = allocator::AllocatorPipeline::kHoldRejected;
  // The held ones one at a time, each said again until answered (the stream is best effort and
  // a lost one would shift the count); a repeat is answered again, not counted again.
  for (int n = 0; n < kHold; ++n) {
    send_wrench(false);
    const std::uint64_t sent = k;
    const bool answered = spin_until(
        [&] {
          if (!commands.empty() && commands.back().hdr.origin_ns == sent) return true;
          --k;
          send_wrench(false);
          return false;
        },
        10s, node);
    ASSERT_TRUE(answered) << "bad wrench " << n + 1 << " of the hold\n" << service.output();
  }
  for (int n = 0; n < 200; ++n) {
    send_wrench(false);
    node.spin_once(std::chrono::microseconds(500));
  }
  const std::uint64_t last_bad = k;
  ASSERT_TRUE(spin_until(
      [&] {
        send_wrench(true);
        return commands.back().hdr.origin_ns > last_bad;
      },
      30s, node))
      << service.output();
  std::size_t held = 0, unanswered = 0;
  for (const auto& c : commands) {
    if (c.hdr.origin_ns < first_bad || c.hdr.origin_ns > last_bad) continue;
    if (c.hdr.origin_ns - first_bad < kHold) {
      ++held;
      EXPECT_TRUE(c.armed);
    } else {
      ++unanswered;
    }
  }
  EXPECT_GT(held, 0u) << service.output();
  EXPECT_EQ(unanswered, 0u) << "commands published for wrenches past the hold";
  EXPECT_TRUE(commands.back().armed) << "a good wrench flies again";
}

}  // namespace
}  // namespace omni::test
