#ifndef OMNI_BUS_FASTDDS_IMU_WIRE_HPP
#define OMNI_BUS_FASTDDS_IMU_WIRE_HPP

// fastddsgen's Imu and its type support, for code that talks to Fast DDS without lib/bus: the
// bare reference in bench/ and the repair test. The generated classes are compiled with the IDL's
// top module renamed (lib/bus/CMakeLists.txt), so here they are omni_fastdds::msg::Imu, apart
// from lib/bus's plain omni::msg::Imu.
#pragma push_macro("omni")
#define omni omni_fastdds
#include "omni/msg/imu.h"
#include "omni/msg/imuPubSubTypes.h"
#pragma pop_macro("omni")

#endif  // OMNI_BUS_FASTDDS_IMU_WIRE_HPP
