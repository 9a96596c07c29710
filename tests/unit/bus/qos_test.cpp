// Which QoS a reader takes: the pipeline reads a lockstep step's hops best effort, a recorder
// reads every lockstep stream as its writer offers it (docs/ARCHITECTURE.md, "A lockstep step
// is said again").
#include "omni/bus/qos.hpp"

#include <gtest/gtest.h>

#include "omni/bus/topics.hpp"

namespace omni::bus {
namespace {

TEST(Qos, AStepsHopsAreReadBestEffortByTheirStagesAndReliablyByARecorder) {
  const Qos hops[] = {topics::imu.lockstep, topics::vehicle_state.lockstep,
                      topics::wrench_setpoint.lockstep, topics::actuator_command.lockstep,
                      topics::allocator_status.lockstep};
  for (const Qos& q : hops) {
    EXPECT_EQ(q.reliability, Reliability::kReliable) << "the writer";
    EXPECT_EQ(q.for_ordinary_reader().reliability, Reliability::kBestEffort);
    EXPECT_EQ(q.for_ordinary_reader().durability, Durability::kVolatile);
    EXPECT_EQ(q.for_recorder().reliability, Reliability::kReliable);
    EXPECT_EQ(q.for_recorder().durability, Durability::kTransientLocal);
  }
}

TEST(Qos, EverythingElseInLockstepIsReadReliably) {
  const Qos others[] = {topics::mocap_pose.lockstep,      topics::ground_truth.lockstep,
                        topics::clock.lockstep,           topics::trajectory_setpoint.lockstep,
                        topics::command.lockstep,         topics::hal_status.lockstep,
                        topics::estimator_status.lockstep};
  for (const Qos& q : others) {
    EXPECT_EQ(q.for_ordinary_reader().reliability, Reliability::kReliable);
    EXPECT_EQ(q.for_recorder().reliability, Reliability::kReliable);
  }
  // Real time reads the streams best effort, as they are written.
  EXPECT_EQ(topics::imu.realtime.for_ordinary_reader(), topics::imu.realtime);
}

}  // namespace
}  // namespace omni::bus
