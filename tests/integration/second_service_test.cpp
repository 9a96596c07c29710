// A second copy of a service started on the domain of a vehicle in a hover, by hand beside the
// graph's own, as someone testing on the companion might.
//
// A second HAL (omni-hal-sim): its imu, hal_status and ground_truth interleave with the flying
// HAL's. Before, the estimator restarted its filter at every switch between the two clocks, and the
// controller took the newcomer's "disarmed" for the flying HAL's and cut the motors at 1.5 m. Now
// both stay on the HAL they were following: the hover goes on, the newcomer's samples are refused
// and counted, and once landed no arm is taken while it speaks.
#include <gtest/gtest.h>

#include <csignal>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "domain_lease.hpp"
#include "hover_observer.hpp"
#include "process.hpp"

namespace omni::test {
namespace {

TEST(SecondHal, AHalStartedBesideTheFlyingOneDoesNotTakeTheVehicle) {
  const int domain = test_domain();
  Process launcher({OMNI_BIN_LAUNCH, OMNI_SIM_GRAPH, "--domain", std::to_string(domain)});
  Observer o(domain);
  ASSERT_TRUE(o.hover()) << launcher.output();
  o.followed_clock_ = o.hal_.hdr.clock_id;
  ASSERT_NE(o.followed_clock_, 0u);
  const std::uint64_t estimator_rejected = o.health_["estimator"].rejected_inputs;
  const std::uint64_t controller_rejected = o.health_["controller"].rejected_inputs;
  o.watch_truth_ = true;

  Process second({OMNI_BIN_HAL_SIM, "--domain", std::to_string(domain), "--seed", "9"});
  ASSERT_TRUE(o.until([&] { return o.other_hal_.hdr.clock_id != 0; }, 20s))
      << "the second HAL never spoke\n"
      << second.output();
  o.until([] { return false; }, 3s);
  o.watch_truth_ = false;

  EXPECT_FALSE(o.left_hold_) << "flight mode " << int(o.controller_.flight_mode) << "\n"
                             << launcher.output();
  EXPECT_TRUE(o.hal_.armed) << "the flying HAL kept its motors";
  EXPECT_EQ(o.hal_.failsafe, msg::FAILSAFE_NONE);
  EXPECT_GT(o.lowest_m_, 1.3) << "the hover at 1.5 m held";
  EXPECT_LT(o.fastest_descent_, 0.3);
  // What kept it there: the second HAL's imu and statuses were heard and refused.
  EXPECT_GT(o.health_["estimator"].rejected_inputs, estimator_rejected + 100);
  EXPECT_GT(o.health_["controller"].rejected_inputs, controller_rejected + 5);
  EXPECT_EQ(o.controller_.flight_mode, msg::FLIGHT_HOLD);

  // Landed with the second HAL still speaking: no arm is taken while it does.
  EXPECT_TRUE(o.command(msg::CMD_LAND, "controller", {"controller"}));
  EXPECT_TRUE(o.until(
      [&] {
        return !o.hal_.armed && o.hal_.on_ground &&
               o.controller_.flight_mode == msg::FLIGHT_DISARMED;
      },
      30s))
      << launcher.output();
  const auto arm = o.answer_of(msg::CMD_ARM, "controller", "controller");
  ASSERT_TRUE(arm.has_value());
  EXPECT_EQ(arm->result, msg::ACK_REJECTED);
  EXPECT_EQ(std::string(arm->reason.view()), "a second HAL is on the domain: stop one of them");
  second.signal(SIGTERM);
  EXPECT_TRUE(second.wait(10s).has_value());
  launcher.signal(SIGTERM);
  EXPECT_TRUE(launcher.wait(20s).has_value());
}

// A graph hovering at 1.5 m, and a second copy of one of its services started beside it.
class BesideTheHover : public ::testing::Test {
 protected:
  BesideTheHover()
      : domain_(test_domain()),
        launcher_({OMNI_BIN_LAUNCH, OMNI_SIM_GRAPH, "--domain", std::to_string(domain_)}),
        o(domain_) {}

  // Hovers, starts `binary` on the graph's domain, waits until `service`'s health is the
  // newcomer's, and watches the hover for 3 s with both up. `before` is the health from before.
  ::testing::AssertionResult hover_with_a_second(const char* binary, const std::string& service) {
    if (!o.hover()) return ::testing::AssertionFailure() << "no hover\n" << launcher_.output();
    before = o.health_;
    o.watch_truth_ = true;
    second_.emplace(std::vector<std::string>{binary, "--domain", std::to_string(domain_)});
    if (!o.until([&] { return o.health_[service].pid == second_->pid(); }, 20s)) {
      return ::testing::AssertionFailure() << "the second " << service << " never spoke\n"
                                           << second_->output();
    }
    o.until([] { return false; }, 3s);
    o.watch_truth_ = false;
    return ::testing::AssertionSuccess();
  }

  void expect_the_hover_held() {
    EXPECT_TRUE(o.hal_.armed) << "the HAL kept its motors";
    EXPECT_EQ(o.hal_.failsafe, msg::FAILSAFE_NONE);
    EXPECT_GT(o.lowest_m_, 1.3) << "the hover at 1.5 m held\n" << launcher_.output();
    EXPECT_LT(o.fastest_descent_, 0.3);
    EXPECT_LT(o.max_tilt_deg_, 5.0);
  }

  // That the second one's inputs were heard and refused, by the service that follows one of them,
  // and that it said so in a line of its own (runtime::SourceLog).
  void expect_refused_by(const std::string& service, const std::string& said) {
    const std::uint64_t from = before[service].rejected_inputs;
    EXPECT_TRUE(o.until([&] { return o.health_[service].rejected_inputs > from + 1000; }, 5s))
        << o.health_[service].rejected_inputs - from;
    EXPECT_NE(launcher_.output().find(said), std::string::npos) << launcher_.output();
  }

  void stop_the_second() {
    second_->signal(SIGTERM);
    EXPECT_TRUE(second_->wait(10s).has_value());
    second_.reset();
  }

  void TearDown() override {
    if (second_) stop_the_second();
    launcher_.signal(SIGTERM);
    EXPECT_TRUE(launcher_.wait(20s).has_value());
  }

  std::string launcher_output() const { return launcher_.output(); }

 private:
  int domain_;
  Process launcher_;

 protected:
  Observer o;
  std::map<std::string, msg::Health> before;

 private:
  std::optional<Process> second_;
};

// The same mistake with the controller: a second omni-controller, disarmed, answers every state
// the flying one answers. The allocator allocated both wrench streams, and the HAL took the second
// one's motors-off commands between the flying one's: the vehicle fell from 1.5 m at 4.7 m/s. Now
// the allocator follows the controller it was following (source_id), and refuses the other's.
class SecondController : public BesideTheHover {};
TEST_F(SecondController, AControllerStartedBesideTheFlyingOneDoesNotTakeTheVehicle) {
  ASSERT_TRUE(hover_with_a_second(OMNI_BIN_CONTROLLER, "controller"));
  expect_the_hover_held();
  expect_refused_by("allocator", "wrench_setpoint: another controller (source_id");
  stop_the_second();
  // Its statuses said DISARMED beside the flying one's; alone again, the flying one still holds.
  o.controller_ = {};
  EXPECT_TRUE(o.until([&] { return o.controller_.flight_mode == msg::FLIGHT_HOLD; }, 5s))
      << "flight mode " << int(o.controller_.flight_mode) << "\n"
      << launcher_output();
  EXPECT_EQ(o.controller_.failsafe, msg::CONTROLLER_FAILSAFE_NONE);
}

// And with the estimator: a second omni-estimator answers the same imu, uninitialised until its
// first poses and then from a filter of its own. The controller flew whichever state came first,
// and landed the vehicle on the uninitialised ones. Now it follows the estimator it was following
// (source_id), and refuses the other's.
class SecondEstimator : public BesideTheHover {};
TEST_F(SecondEstimator, AnEstimatorStartedBesideTheFlyingOneDoesNotTakeTheVehicle) {
  ASSERT_TRUE(hover_with_a_second(OMNI_BIN_ESTIMATOR, "estimator"));
  EXPECT_FALSE(o.left_hold_) << "flight mode " << int(o.controller_.flight_mode) << "\n"
                             << launcher_output();
  EXPECT_EQ(o.controller_.failsafe, msg::CONTROLLER_FAILSAFE_NONE);
  expect_the_hover_held();
  expect_refused_by("controller", "vehicle_state: another estimator (source_id");
}

// A second omni-allocator follows the flying controller's wrenches as the first does, so the two
// answer each state alike and the HAL flies either: nothing of it reaches the rotors wrong.
class SecondAllocator : public BesideTheHover {};
TEST_F(SecondAllocator, AnAllocatorStartedBesideTheFlyingOneLeavesTheHoverAlone) {
  ASSERT_TRUE(hover_with_a_second(OMNI_BIN_ALLOCATOR, "allocator"));
  EXPECT_FALSE(o.left_hold_) << "flight mode " << int(o.controller_.flight_mode) << "\n"
                             << launcher_output();
  EXPECT_EQ(o.controller_.failsafe, msg::CONTROLLER_FAILSAFE_NONE);
  expect_the_hover_held();
}

}  // namespace
}  // namespace omni::test
