// Before their algorithms land, the services still keep DESIGN.md §5's
// rule of one output per input, copy origin_ns, and keep the motors safe.
#include <gtest/gtest.h>

#include "omni/allocator/allocator_pipeline.hpp"
#include "omni/controller/controller_pipeline.hpp"
#include "omni/estimator/estimator_pipeline.hpp"
#include "omni/hal_sim/hal_sim_status.hpp"
#include "omni/model/vehicle.hpp"

namespace omni {
namespace {

model::VehicleSpec x500() {
  return model::load_vehicle_file(std::string(OMNI_SOURCE_DIR) +
                                  "/deploy/vehicles/x500-gimbal.yaml");
}

TEST(PipelinePlaceholders, EachStageAnswersEveryInputCarryingItsOrigin) {
  estimator::EstimatorPipeline est;
  controller::ControllerPipeline ctl;
  allocator::AllocatorPipeline alloc(x500());
  for (std::uint64_t k = 1; k <= 5; ++k) {
    msg::Imu imu;
    imu.hdr = {k * 1000, k * 1000, k, 9};
    const msg::VehicleState s = est.on_imu(imu);
    EXPECT_EQ(s.hdr.origin_ns, imu.hdr.stamp_ns);
    EXPECT_EQ(s.hdr.seq, k);
    EXPECT_EQ(s.status, msg::ESTIMATE_UNINITIALISED);
    const msg::WrenchSetpoint w = ctl.on_state(s);
    EXPECT_EQ(w.hdr.origin_ns, imu.hdr.stamp_ns);
    EXPECT_FALSE(w.armed);
    EXPECT_EQ(w.status, msg::WRENCH_DISARMED);
    const auto& out = alloc.on_wrench(w);
    EXPECT_EQ(out.command.hdr.origin_ns, imu.hdr.stamp_ns);
    EXPECT_EQ(out.status.hdr.origin_ns, imu.hdr.stamp_ns);
    EXPECT_EQ(out.command.hdr.clock_id, 9u);
    EXPECT_FALSE(out.command.armed);
    EXPECT_EQ(out.command.rotor_count, 4);
    for (double t : out.command.thrust_n) EXPECT_EQ(t, 0.0);
  }
}

TEST(PipelinePlaceholders, NothingArmsBeforeItCanFly) {
  msg::Command arm;
  arm.kind = msg::CMD_ARM;
  const char* reason = nullptr;
  EXPECT_EQ(controller::ControllerPipeline{}.judge(arm, reason), msg::ACK_REJECTED);
  EXPECT_NE(std::string(reason).find("not implemented"), std::string::npos);
  hal_sim::HalSimStatus hal(x500());
  EXPECT_EQ(hal.judge(arm, reason), msg::ACK_REJECTED);
  EXPECT_FALSE(hal.status(1).ready);
  msg::Command kill;
  kill.kind = msg::CMD_KILL;
  EXPECT_EQ(hal.judge(kill, reason), msg::ACK_ACCEPTED);
}

TEST(PipelinePlaceholders, TheAllocatorReportsAllDemandAsUnallocated) {
  allocator::AllocatorPipeline alloc(x500());
  msg::WrenchSetpoint w;
  w.force_frd_n = {1, 2, -20};
  w.torque_frd_nm = {0.1, 0.2, 0.3};
  const auto& out = alloc.on_wrench(w);
  EXPECT_EQ(out.status.unallocated_force_frd_n, w.force_frd_n);
  EXPECT_EQ(out.status.unallocated_torque_frd_nm, w.torque_frd_nm);
}

}  // namespace
}  // namespace omni
