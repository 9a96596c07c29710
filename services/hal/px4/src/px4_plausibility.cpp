#include "omni/hal_px4/px4_plausibility.hpp"

#include <cmath>

#include "float_triad.hpp"
#include "px4_msgs/msg/VehicleStatus.hpp"

namespace omni::hal_px4 {

namespace {
namespace Status = px4_msgs::msg::VehicleStatus_Constants;
}  // namespace

const char* to_string(Px4Plausibility::Verdict v) {
  switch (v) {
    case Px4Plausibility::Verdict::kPending:
      return "pending";
    case Px4Plausibility::Verdict::kPlausible:
      return "plausible";
    case Px4Plausibility::Verdict::kImplausible:
      return "implausible";
  }
  return "?";
}

void Px4Plausibility::fail(const std::string& what) {
  if (verdict_ != Verdict::kPending) return;
  verdict_ = Verdict::kImplausible;
  reason_ = what +
            ": this does not decode as PX4 1.16 data; omni-hal-px4 needs PX4 v1.16 "
            "(px4_msgs release/1.16). An older or newer PX4 lays its messages out differently.";
}

void Px4Plausibility::update() {
  if (verdict_ == Verdict::kPending && sensor_samples_ >= kSensorSamples &&
      status_samples_ >= kStatusSamples) {
    verdict_ = Verdict::kPlausible;
  }
}

void Px4Plausibility::restart_if_rebooted(bool went_back, std::uint64_t last_arrival_ns,
                                          std::uint64_t arrival_ns) {
  if (!went_back || arrival_ns < last_arrival_ns + kRestartSilenceNs) return;
  sensor_samples_ = 0;
  status_samples_ = 0;
  ++restarts_;
}

void Px4Plausibility::on_sensor_combined(const px4_msgs::msg::dds_::SensorCombined_& s,
                                         std::uint64_t arrival_ns) {
  if (verdict_ != Verdict::kPending) return;
  if (sensor_samples_ > 0 && s.timestamp != 0) {
    restart_if_rebooted(s.timestamp <= last_sensor_us_, sensor_arrival_ns_, arrival_ns);
  }
  if (s.timestamp == 0 || (sensor_samples_ > 0 && s.timestamp <= last_sensor_us_)) {
    return fail("sensor_combined timestamps do not advance");
  }
  // An hour between two IMU samples is not a PX4 running at IMU_INTEG_RATE.
  if (sensor_samples_ > 0 && s.timestamp - last_sensor_us_ > 3'600'000'000ULL) {
    return fail("sensor_combined timestamps jump");
  }
  if (!finite3(s.gyro_rad) || !finite3(s.accelerometer_m_s2)) {
    return fail("sensor_combined has non-finite values");
  }
  // +-2000 deg/s and +-16 g are the widest ranges of PX4's IMU drivers.
  if (norm3(s.gyro_rad) > 60.0 || norm3(s.accelerometer_m_s2) > 400.0) {
    return fail("sensor_combined values beyond any IMU's range");
  }
  if (s.gyro_integral_dt == 0 || s.gyro_integral_dt > 100'000 || s.accelerometer_integral_dt == 0 ||
      s.accelerometer_integral_dt > 100'000) {
    return fail("sensor_combined integration intervals are not IMU_INTEG_RATE-like");
  }
  last_sensor_us_ = s.timestamp;
  sensor_arrival_ns_ = arrival_ns;
  ++sensor_samples_;
  update();
}

void Px4Plausibility::on_vehicle_status(const px4_msgs::msg::dds_::VehicleStatus_& s,
                                        std::uint64_t arrival_ns) {
  if (verdict_ != Verdict::kPending) return;
  if (status_samples_ > 0 && s.timestamp != 0) {
    restart_if_rebooted(s.timestamp < last_status_us_, status_arrival_ns_, arrival_ns);
  }
  if (s.timestamp == 0 || (status_samples_ > 0 && s.timestamp < last_status_us_)) {
    return fail("vehicle_status timestamps do not advance");
  }
  if (s.arming_state != Status::ARMING_STATE_DISARMED &&
      s.arming_state != Status::ARMING_STATE_ARMED) {
    return fail("vehicle_status arming_state " + std::to_string(s.arming_state) +
                " is not a PX4 arming state");
  }
  if (s.nav_state >= Status::NAVIGATION_STATE_MAX) {
    return fail("vehicle_status nav_state " + std::to_string(s.nav_state) + " is out of range");
  }
  if (s.vehicle_type > Status::VEHICLE_TYPE_ROVER) {
    return fail("vehicle_status vehicle_type " + std::to_string(s.vehicle_type) +
                " is out of range");
  }
  last_status_us_ = s.timestamp;
  status_arrival_ns_ = arrival_ns;
  ++status_samples_;
  update();
}

void Px4Plausibility::on_vehicle_odometry(const px4_msgs::msg::dds_::VehicleOdometry_& o) {
  if (verdict_ != Verdict::kPending) return;
  const auto& q = o.q;
  if (!std::isfinite(q[0])) return;  // PX4 sends NaN while it has no attitude
  const double n = std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] +
                             double(q[3]) * q[3]);
  if (std::abs(n - 1.0) > 0.01) return fail("vehicle_odometry quaternion is not unit");
  if (o.pose_frame > 2 || o.velocity_frame > 3) {
    return fail("vehicle_odometry frame enums are out of range");
  }
}

}  // namespace omni::hal_px4
