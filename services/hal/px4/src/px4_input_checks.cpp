#include "omni/hal_px4/px4_input_checks.hpp"

#include <cmath>

#include "float_triad.hpp"
#include "omni/hal_px4/px4_clock.hpp"
#include "omni/msg/mocap_pose_check.hpp"

namespace omni::hal_px4 {

namespace {
namespace Status = px4_msgs::msg::VehicleStatus_Constants;
}  // namespace

std::optional<std::string> check_sensor_combined(const px4_msgs::msg::dds_::SensorCombined_& s,
                                                 msg::StampOrder& order) {
  if (s.timestamp == 0) return "sensor_combined timestamp is 0";
  const auto stamp_ns = px4_stamp_ns(s.timestamp);
  if (!stamp_ns) return "sensor_combined timestamp " + std::to_string(s.timestamp) + " is absurd";
  if (!finite3(s.gyro_rad)) return "sensor_combined gyro_rad is not finite";
  if (!finite3(s.accelerometer_m_s2)) return "sensor_combined accelerometer_m_s2 is not finite";
  // +-2000 deg/s and +-16 g bound every IMU PX4 supports.
  if (norm3(s.gyro_rad) > 60.0) return "sensor_combined gyro_rad beyond any IMU's range";
  if (norm3(s.accelerometer_m_s2) > 400.0) {
    return "sensor_combined accelerometer_m_s2 beyond any IMU's range";
  }
  // Last, so that a sample bad in its values is no vote for a jump its stamp makes.
  switch (order.judge(*stamp_ns)) {
    case msg::StampOrder::Verdict::kInOrder:
      break;
    case msg::StampOrder::Verdict::kNotAfter:
      return "sensor_combined timestamp " + std::to_string(s.timestamp) +
             " does not advance past " + std::to_string(order.last_ns() / 1000);
    case msg::StampOrder::Verdict::kJumpedAhead:
      return "sensor_combined timestamp " + std::to_string(s.timestamp) +
             " jumped too far ahead of " + std::to_string(order.last_ns() / 1000);
  }
  return std::nullopt;
}

std::optional<std::string> check_vehicle_status(const px4_msgs::msg::dds_::VehicleStatus_& s) {
  if (s.arming_state != Status::ARMING_STATE_DISARMED &&
      s.arming_state != Status::ARMING_STATE_ARMED) {
    return "vehicle_status arming_state " + std::to_string(s.arming_state) + " is unknown";
  }
  if (s.nav_state >= Status::NAVIGATION_STATE_MAX) {
    return "vehicle_status nav_state " + std::to_string(s.nav_state) + " is out of range";
  }
  return std::nullopt;
}

std::optional<std::string> check_timesync(const px4_msgs::msg::dds_::TimesyncStatus_& t) {
  // A round trip of a second is no sync; PX4 itself discards such samples.
  if (t.round_trip_time > 1'000'000) {
    return "timesync_status round trip " + std::to_string(t.round_trip_time) + " us";
  }
  // Both ends count from their own boot or epoch: a century apart is a corrupt sample, and in
  // nanoseconds it would no longer fit 64 bits.
  constexpr std::int64_t kMaxOffsetUs = 3'200'000'000'000'000;  // ~100 years
  if (t.estimated_offset > kMaxOffsetUs || t.estimated_offset < -kMaxOffsetUs) {
    return "timesync_status estimated_offset " + std::to_string(t.estimated_offset) +
           " us is beyond any clock";
  }
  return std::nullopt;
}

std::optional<std::string> check_mocap_pose(const msg::MocapPose& pose,
                                            const msg::MocapPoseLimits& limits) {
  if (const char* fault = msg::mocap_pose_fault(pose, limits)) {
    return std::string("mocap_pose ") + fault;
  }
  return std::nullopt;
}

}  // namespace omni::hal_px4
