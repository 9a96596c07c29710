#include <gtest/gtest.h>

#include "omni/hal_sim/hal_sim_status.hpp"
#include "omni/model/vehicle.hpp"

namespace omni {
namespace {

TEST(HalSimStatus, KillIsAlwaysAccepted) {
  hal_sim::HalSimStatus hal(model::load_vehicle_file(std::string(OMNI_SOURCE_DIR) +
                                                     "/deploy/vehicles/x500-gimbal.yaml"));
  msg::Command kill;
  kill.kind = msg::CMD_KILL;
  const char* reason = nullptr;
  EXPECT_EQ(hal.judge(kill, reason), msg::ACK_ACCEPTED);
}

}  // namespace
}  // namespace omni
