#ifndef OMNI_HAL_PX4_BATTERY_MONITOR_HPP
#define OMNI_HAL_PX4_BATTERY_MONITOR_HPP

#include <cstdint>
#include <optional>
#include <string>

#include "omni/msg/stamp_order.hpp"
#include "px4_msgs/msg/BatteryStatus.hpp"

namespace omni::hal_px4 {

// The battery as PX4's battery_status tells it: the charge hal_status reports to the graph (its
// low-battery failsafe) and the scale the motors are compensated by. A sample stamped before the
// last one taken is refused, so a late one cannot report an older charge. After a silence the
// battery is unknown rather than held at an old figure, and its next sample starts a new order
// (PX4 may have restarted, its clock with it).
class BatteryMonitor {
 public:
  static constexpr std::uint64_t kSilenceNs = 5'000'000'000;

  // Why the sample is refused, or nothing when taken or when it says no battery is connected.
  std::optional<std::string> on_status(const px4_msgs::msg::dds_::BatteryStatus_& b,
                                       std::uint64_t now_ns);
  // True once, when the battery has just been silent for kSilenceNs.
  bool fell_silent(std::uint64_t now_ns);
  // PX4 rebooted, its clock with it: the next sample starts a new order, the charge kept till then.
  void on_px4_restart() { order_.restart(); }

  bool known() const { return known_; }
  double voltage_v() const { return voltage_v_; }
  double remaining() const { return remaining_; }  // 0..1, or -1 unknown
  double scale() const { return scale_; }          // >= 1; 1 without a usable one

 private:
  // A gap shorter than the silence does not start a new order, so the sample after it may lead
  // the last one by up to the silence and a period: twice the silence takes it at once.
  msg::StampOrder order_{/*equal_allowed=*/false, 2 * kSilenceNs};
  bool known_ = false;
  std::uint64_t heard_ns_ = 0;
  double voltage_v_ = 0.0;
  double remaining_ = -1.0;
  double scale_ = 1.0;
};

}  // namespace omni::hal_px4

#endif
