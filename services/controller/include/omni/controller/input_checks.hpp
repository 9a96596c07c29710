#ifndef OMNI_CONTROLLER_INPUT_CHECKS_HPP
#define OMNI_CONTROLLER_INPUT_CHECKS_HPP

// Plausibility checks of every message the controller takes in. Each returns
// nullptr for an acceptable message, else the reason it is rejected.

#include "omni/msg/allocator_status.hpp"
#include "omni/msg/health.hpp"
#include "omni/msg/trajectory_setpoint.hpp"
#include "omni/msg/vehicle_state.hpp"

namespace omni::controller {

inline constexpr double kMaxPosition_m = 1e4;
inline constexpr double kMaxSpeed_m_s = 100.0;
inline constexpr double kMaxAccel_m_s2 = 100.0;
inline constexpr double kMaxRate_rad_s = 50.0;
inline constexpr double kMaxWrench = 1e4;  // N or N m, far beyond any rotor

const char* check_state(const msg::VehicleState& s);
const char* check_setpoint(const msg::TrajectorySetpoint& s);
const char* check_allocator_status(const msg::AllocatorStatus& s);
const char* check_hal_status(const msg::HalStatus& s);

}  // namespace omni::controller

#endif
