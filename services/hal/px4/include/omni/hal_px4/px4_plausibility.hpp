#ifndef OMNI_HAL_PX4_PX4_PLAUSIBILITY_HPP
#define OMNI_HAL_PX4_PX4_PLAUSIBILITY_HPP

#include <cstdint>
#include <string>

#include "px4_msgs/msg/SensorCombined.hpp"
#include "px4_msgs/msg/VehicleOdometry.hpp"
#include "px4_msgs/msg/VehicleStatus.hpp"

namespace omni::hal_px4 {

// The message layouts are pinned to PX4 1.16. Another release's layout under
// the same type name decodes as garbage without any DDS error, so the first
// samples are checked for things a real PX4 cannot send: timestamps that do
// not advance, non-finite or impossible sensor values, enums out of range,
// quaternions that are not unit. The verdict is final once reached.
//
// `arrival_ns` is when the sample came (the HAL's monotonic clock). A timestamp that went back
// after a silence of kRestartSilenceNs is PX4 rebooting while the check was pending, not
// garbage: the check starts over on the rebooted PX4's data, where before it failed for good.
class Px4Plausibility {
 public:
  enum class Verdict : std::uint8_t { kPending, kPlausible, kImplausible };

  // Samples needed before the verdict.
  static constexpr int kSensorSamples = 20;
  static constexpr int kStatusSamples = 2;
  // The link's status timeout: PX4 is not silent that long while it runs.
  static constexpr std::uint64_t kRestartSilenceNs = 1'000'000'000;

  void on_sensor_combined(const px4_msgs::msg::dds_::SensorCombined_& s, std::uint64_t arrival_ns);
  void on_vehicle_status(const px4_msgs::msg::dds_::VehicleStatus_& s, std::uint64_t arrival_ns);
  void on_vehicle_odometry(const px4_msgs::msg::dds_::VehicleOdometry_& o);

  Verdict verdict() const { return verdict_; }
  // For a refusal: what was wrong, and which PX4 this HAL needs.
  const std::string& reason() const { return reason_; }
  // Times the pending check started over for a PX4 reboot, for the log.
  int restarts() const { return restarts_; }

 private:
  void fail(const std::string& what);
  void update();
  // A stream's stamp that went back after a silence since `last_arrival_ns`: PX4 rebooted, and
  // the counts of both streams start over.
  void restart_if_rebooted(bool went_back, std::uint64_t last_arrival_ns, std::uint64_t arrival_ns);

  Verdict verdict_ = Verdict::kPending;
  std::string reason_;
  int sensor_samples_ = 0;
  int status_samples_ = 0;
  int restarts_ = 0;
  std::uint64_t last_sensor_us_ = 0;
  std::uint64_t last_status_us_ = 0;
  std::uint64_t sensor_arrival_ns_ = 0;
  std::uint64_t status_arrival_ns_ = 0;
};

const char* to_string(Px4Plausibility::Verdict v);

}  // namespace omni::hal_px4

#endif
