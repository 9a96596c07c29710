#pragma once

namespace omni::model {

// The value PX4 uses (CONSTANTS_ONE_G), so hover figures match PX4's logs.
inline constexpr double kStandardGravity_m_s2 = 9.80665;

}  // namespace omni::model
