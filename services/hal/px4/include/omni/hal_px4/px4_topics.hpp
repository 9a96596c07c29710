#ifndef OMNI_HAL_PX4_PX4_TOPICS_HPP
#define OMNI_HAL_PX4_PX4_TOPICS_HPP

#include <string_view>

#include "omni/bus/foreign_topic.hpp"
#include "omni/foreign/px4_msgs.hpp"

namespace omni::hal_px4 {

namespace px4 = px4_msgs::msg::dds_;

// The uORB topics of PX4 1.16's bridge (src/modules/uxrce_dds_client/
// dds_topics.yaml) that the HAL and the emulator use, under an optional
// namespace (UXRCE_DDS_NS_IDX / the client's -n). vehicle_status carries
// MESSAGE_VERSION 1, hence its _v1 suffix.
struct Px4Topics {
  // PX4 reads these.
  bus::ForeignTopic<px4::OffboardControlMode_> offboard_control_mode;
  bus::ForeignTopic<px4::ActuatorMotors_> actuator_motors;
  bus::ForeignTopic<px4::ActuatorServos_> actuator_servos;
  bus::ForeignTopic<px4::VehicleCommand_> vehicle_command;
  bus::ForeignTopic<px4::VehicleOdometry_> vehicle_visual_odometry;
  // PX4 writes these.
  bus::ForeignTopic<px4::SensorCombined_> sensor_combined;
  bus::ForeignTopic<px4::VehicleStatus_> vehicle_status;
  bus::ForeignTopic<px4::VehicleCommandAck_> vehicle_command_ack;
  bus::ForeignTopic<px4::TimesyncStatus_> timesync_status;
  bus::ForeignTopic<px4::BatteryStatus_> battery_status;
  bus::ForeignTopic<px4::VehicleOdometry_> vehicle_odometry;

  explicit Px4Topics(std::string_view ns)
      : offboard_control_mode(bus::px4_in<px4::OffboardControlMode_>(ns, "offboard_control_mode")),
        actuator_motors(bus::px4_in<px4::ActuatorMotors_>(ns, "actuator_motors")),
        actuator_servos(bus::px4_in<px4::ActuatorServos_>(ns, "actuator_servos")),
        vehicle_command(bus::px4_in<px4::VehicleCommand_>(ns, "vehicle_command", 8)),
        vehicle_visual_odometry(bus::px4_in<px4::VehicleOdometry_>(ns, "vehicle_visual_odometry")),
        sensor_combined(bus::px4_out<px4::SensorCombined_>(ns, "sensor_combined")),
        vehicle_status(bus::px4_out<px4::VehicleStatus_>(ns, "vehicle_status_v1")),
        vehicle_command_ack(bus::px4_out<px4::VehicleCommandAck_>(ns, "vehicle_command_ack", 8)),
        timesync_status(bus::px4_out<px4::TimesyncStatus_>(ns, "timesync_status")),
        battery_status(bus::px4_out<px4::BatteryStatus_>(ns, "battery_status")),
        vehicle_odometry(bus::px4_out<px4::VehicleOdometry_>(ns, "vehicle_odometry")) {}
};

}  // namespace omni::hal_px4

#endif
