#ifndef OMNI_BUS_FOREIGN_TOPIC_HPP
#define OMNI_BUS_FOREIGN_TOPIC_HPP

#include <string>
#include <string_view>

#include "omni/bus/qos.hpp"

namespace omni::bus {

// A topic whose name, type and QoS another system defines (PX4's uXRCE-DDS
// bridge, a ROS 2 node). Unlike Topic, its name is only known at run time (a
// namespace), its QoS does not follow our profile, and its writers and readers
// may differ in QoS, as PX4's do. The type is a foreign set's plain struct
// (omni/foreign/<set>.hpp), registered under the peer's type name.
template <class T>
struct ForeignTopic {
  using Type = T;
  std::string name;  // the DDS topic name, e.g. "rt/fmu/out/vehicle_status_v1"
  Qos writer;
  Qos reader;
};

namespace qos {
// PX4's uxrce_dds_client: its data writers are best-effort, transient-local,
// keep-last; its data readers best-effort, volatile (PX4 1.16,
// src/modules/uxrce_dds_client/dds_topics.h.em). Ours are declared the same
// way, so the PX4 emulator and the HAL each match the real other side.
inline constexpr Qos kPx4Writer{
    Reliability::kBestEffort, Durability::kTransientLocal, 1, 0, {}, {}};
inline constexpr Qos kPx4Reader{Reliability::kBestEffort, Durability::kVolatile, 1, 0, {}, {}};
// ROS 2: rclcpp's default publisher QoS (reliable, volatile, keep-last 10).
// A best-effort volatile reader matches it and the sensor-data profile alike.
inline constexpr Qos kRos2DefaultWriter{
    Reliability::kReliable, Durability::kVolatile, 10, 0, {}, {}};
inline constexpr Qos kRos2SensorReader{
    Reliability::kBestEffort, Durability::kVolatile, 1, 0, {}, {}};
}  // namespace qos

// "rt/" + "<ns>/" + "fmu/<direction>/<name>": the names PX4's bridge gives its
// uORB topics (in = PX4 reads them, out = PX4 writes them). `name` carries any
// "_v<N>" suffix of a message with MESSAGE_VERSION > 0, e.g. vehicle_status_v1.
std::string px4_topic_name(std::string_view ns, std::string_view direction, std::string_view name);

// A PX4 bridge topic with PX4's QoS. reader_depth > 1 keeps several samples
// (acks, commands) where one slot could drop one.
template <class T>
ForeignTopic<T> px4_in(std::string_view ns, std::string_view name, std::uint32_t reader_depth = 1) {
  ForeignTopic<T> t{px4_topic_name(ns, "in", name), qos::kPx4Writer, qos::kPx4Reader};
  t.reader.depth = reader_depth;
  return t;
}
template <class T>
ForeignTopic<T> px4_out(std::string_view ns, std::string_view name,
                        std::uint32_t reader_depth = 1) {
  ForeignTopic<T> t{px4_topic_name(ns, "out", name), qos::kPx4Writer, qos::kPx4Reader};
  t.reader.depth = reader_depth;
  return t;
}

// "rt/" + the ROS 2 topic name without its leading '/': how rmw maps a ROS
// topic onto DDS. E.g. "/vrpn_mocap/drone/pose" -> "rt/vrpn_mocap/drone/pose".
std::string ros2_topic_name(std::string_view ros_topic);

template <class T>
ForeignTopic<T> ros2_topic(std::string_view ros_topic) {
  return {ros2_topic_name(ros_topic), qos::kRos2DefaultWriter, qos::kRos2SensorReader};
}

}  // namespace omni::bus

#endif  // OMNI_BUS_FOREIGN_TOPIC_HPP
