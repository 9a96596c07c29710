#ifndef OMNI_HAL_SIM_HAL_SIM_STATUS_HPP
#define OMNI_HAL_SIM_HAL_SIM_STATUS_HPP

#include <cstdint>

#include "omni/model/vehicle.hpp"
#include "omni/msg/command.hpp"
#include "omni/msg/health.hpp"

namespace omni::hal_sim {

// What the simulated HAL reports before its physics exists: present, not
// ready, disarmed, on the ground; arming is refused.
class HalSimStatus {
 public:
  explicit HalSimStatus(const model::VehicleSpec& vehicle);
  const msg::HalStatus& status(std::uint64_t stamp_ns);
  std::uint8_t judge(const msg::Command& cmd, const char*& reason) const;

 private:
  msg::HalStatus status_{};
};

}  // namespace omni::hal_sim

#endif
