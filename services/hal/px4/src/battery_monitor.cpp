#include "omni/hal_px4/battery_monitor.hpp"

#include <cmath>

#include "omni/hal_px4/actuator_mapping.hpp"
#include "omni/hal_px4/px4_clock.hpp"

namespace omni::hal_px4 {

std::optional<std::string> BatteryMonitor::on_status(const px4_msgs::msg::dds_::BatteryStatus_& b,
                                                     std::uint64_t now_ns) {
  if (!b.connected) return std::nullopt;
  if (!std::isfinite(b.voltage_v) || b.voltage_v < 0.f || b.voltage_v > 100.f) {
    return "battery_status voltage_v " + std::to_string(b.voltage_v);
  }
  const auto stamp_ns = px4_stamp_ns(b.timestamp);
  if (!stamp_ns) return std::string("battery_status timestamp absurd");
  if (!known_) order_.restart();
  if (const char* bad =
          msg::stamp_reason(order_.judge(*stamp_ns), "timestamp not after the previous one")) {
    return std::string("battery_status ") + bad;
  }
  order_.take(*stamp_ns);
  voltage_v_ = b.voltage_v;
  remaining_ =
      std::isfinite(b.remaining) && b.remaining >= 0.f && b.remaining <= 1.f ? b.remaining : -1.0;
  scale_ = ActuatorMapping::usable_battery_scale(b.scale);
  heard_ns_ = now_ns;
  known_ = true;
  return std::nullopt;
}

bool BatteryMonitor::fell_silent(std::uint64_t now_ns) {
  if (!known_ || now_ns <= heard_ns_ + kSilenceNs) return false;
  known_ = false;
  voltage_v_ = 0.0;
  remaining_ = -1.0;
  scale_ = 1.0;
  return true;
}

}  // namespace omni::hal_px4
