// DESIGN.md §5 rule 1: one wrench_setpoint per vehicle_state, even disarmed.
#include <gtest/gtest.h>

#include "omni/controller/controller_pipeline.hpp"

namespace omni {
namespace {

TEST(ControllerPipeline, AnswersEveryStateDisarmedCarryingItsOrigin) {
  controller::ControllerPipeline ctl;
  for (std::uint64_t k = 1; k <= 5; ++k) {
    msg::VehicleState s;
    s.hdr = {k * 1000, k * 1000, k, 9};
    const msg::WrenchSetpoint w = ctl.on_state(s);
    EXPECT_EQ(w.hdr.origin_ns, s.hdr.origin_ns);
    EXPECT_FALSE(w.armed);
    EXPECT_EQ(w.status, msg::WRENCH_DISARMED);
  }
}

TEST(ControllerPipeline, RefusesToArmBeforeItCanFly) {
  msg::Command arm;
  arm.kind = msg::CMD_ARM;
  const char* reason = nullptr;
  EXPECT_EQ(controller::ControllerPipeline{}.judge(arm, reason), msg::ACK_REJECTED);
  EXPECT_NE(std::string(reason).find("not implemented"), std::string::npos);
}

}  // namespace
}  // namespace omni
