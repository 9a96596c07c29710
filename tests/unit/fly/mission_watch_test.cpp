// The mission phase as omni-fly reads it from the controller's statuses, in whatever order
// they and the mission's ack arrive.
#include "omni/fly/mission_watch.hpp"

#include <gtest/gtest.h>

namespace omni::fly {
namespace {

msg::ControllerStatus status(std::uint64_t stamp_ns, std::uint8_t mode, std::uint64_t mission,
                             bool complete = false) {
  msg::ControllerStatus s;
  s.hdr.stamp_ns = stamp_ns;
  s.flight_mode = mode;
  s.mission_command_id = mission;
  s.mission_complete = complete;
  return s;
}

TEST(MissionWatch, AStartSaidBeforeTheAckIsTheStart) {
  MissionWatch w;
  // The controller sends this status before its ack; the script learns the id from the ack.
  w.on_status(status(5'600, msg::FLIGHT_MISSION, 9));
  w.on_status(status(5'700, msg::FLIGHT_MISSION, 9));
  EXPECT_EQ(w.start_ns(), 0u) << "nothing is watched yet";
  w.watch(9);
  EXPECT_EQ(w.start_ns(), 5'600u);
  EXPECT_EQ(w.end_ns(), 0u);
}

TEST(MissionWatch, AStartSaidAfterTheAckIsTheStartToo) {
  MissionWatch w;
  w.on_status(status(5'500, msg::FLIGHT_HOLD, 0));
  w.watch(9);
  EXPECT_EQ(w.start_ns(), 0u);
  w.on_status(status(5'600, msg::FLIGHT_MISSION, 9));
  w.on_status(status(5'700, msg::FLIGHT_MISSION, 9));
  EXPECT_EQ(w.start_ns(), 5'600u);
}

TEST(MissionWatch, TheEndIsTheFirstCompleteStatusAfterTheStart) {
  MissionWatch w;
  w.watch(9);
  w.on_status(status(100, msg::FLIGHT_HOLD, 9, true));
  EXPECT_EQ(w.end_ns(), 0u) << "complete before it ever flew is no end";
  w.on_status(status(200, msg::FLIGHT_MISSION, 9));
  w.on_status(status(900, msg::FLIGHT_HOLD, 9, true));
  w.on_status(status(1'000, msg::FLIGHT_HOLD, 9, true));
  EXPECT_EQ(w.start_ns(), 200u);
  EXPECT_EQ(w.end_ns(), 900u);
}

TEST(MissionWatch, OtherMissionsDoNotCount) {
  MissionWatch w;
  w.on_status(status(100, msg::FLIGHT_MISSION, 4));
  w.on_status(status(300, msg::FLIGHT_HOLD, 4, true));
  w.watch(9);
  EXPECT_EQ(w.start_ns(), 0u);
  EXPECT_EQ(w.end_ns(), 0u);
  w.on_status(status(400, msg::FLIGHT_MISSION, 9));
  EXPECT_EQ(w.start_ns(), 400u);
  w.watch(4);
  EXPECT_EQ(w.start_ns(), 100u);
  EXPECT_EQ(w.end_ns(), 300u);
}

}  // namespace
}  // namespace omni::fly
