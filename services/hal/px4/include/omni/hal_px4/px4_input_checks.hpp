#ifndef OMNI_HAL_PX4_PX4_INPUT_CHECKS_HPP
#define OMNI_HAL_PX4_PX4_INPUT_CHECKS_HPP

#include <cstdint>
#include <optional>
#include <string>

#include "omni/msg/mocap_pose.hpp"
#include "omni/msg/mocap_pose_check.hpp"
#include "omni/msg/stamp_order.hpp"
#include "px4_msgs/msg/SensorCombined.hpp"
#include "px4_msgs/msg/TimesyncStatus.hpp"
#include "px4_msgs/msg/VehicleStatus.hpp"

namespace omni::hal_px4 {

// Per-sample checks of what PX4 sends, after the connect-time plausibility
// verdict: a bad sample is rejected (counted, logged at a limited rate) and
// never reaches the graph. Each returns why a sample is bad, or nothing.
// `order` holds the timestamps taken so far (PX4's us as ns). It is judged here, which counts a
// jump towards its confirmation, and never taken: the caller takes what it accepts. So one
// timestamp from the far future (corrupt) is refused instead of making every later one old.
std::optional<std::string> check_sensor_combined(const px4_msgs::msg::dds_::SensorCombined_& s,
                                                 msg::StampOrder& order);
std::optional<std::string> check_vehicle_status(const px4_msgs::msg::dds_::VehicleStatus_& s);
std::optional<std::string> check_timesync(const px4_msgs::msg::dds_::TimesyncStatus_& t);
// A tracked mocap pose the link forwards to PX4's EKF2 as visual odometry, held to the bounds
// the estimator holds it to (msg::mocap_pose_fault; the limits of its config, --estimator-config).
std::optional<std::string> check_mocap_pose(const msg::MocapPose& pose,
                                            const msg::MocapPoseLimits& limits = {});

}  // namespace omni::hal_px4

#endif
