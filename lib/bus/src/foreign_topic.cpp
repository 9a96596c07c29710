#include "omni/bus/foreign_topic.hpp"

#include <stdexcept>

namespace omni::bus {

namespace {
std::string_view trim_slashes(std::string_view s) {
  while (!s.empty() && s.front() == '/') s.remove_prefix(1);
  while (!s.empty() && s.back() == '/') s.remove_suffix(1);
  return s;
}
}  // namespace

std::string px4_topic_name(std::string_view ns, std::string_view direction, std::string_view name) {
  if (direction != "in" && direction != "out") {
    throw std::invalid_argument("PX4 topic direction must be 'in' or 'out', got '" +
                                std::string(direction) + "'");
  }
  name = trim_slashes(name);
  if (name.empty()) throw std::invalid_argument("PX4 topic name is empty");
  std::string out = "rt/";
  ns = trim_slashes(ns);
  if (!ns.empty()) out.append(ns).append("/");
  out.append("fmu/").append(direction).append("/").append(name);
  return out;
}

std::string ros2_topic_name(std::string_view ros_topic) {
  ros_topic = trim_slashes(ros_topic);
  if (ros_topic.empty()) throw std::invalid_argument("ROS 2 topic name is empty");
  return "rt/" + std::string(ros_topic);
}

}  // namespace omni::bus
