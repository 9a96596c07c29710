// Every foreign type (PX4's px4_msgs, ROS 2's PoseStamped and its parts)
// crosses between the backends in both directions with every field intact,
// under the peer's type name and topic naming, with the peer's QoS.
#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>

#include "domain_lease.hpp"
#include "omni/bus/node.hpp"
#include "omni/foreign/px4_msgs.hpp"
#include "omni/foreign/px4_msgs_test_pattern.hpp"
#include "omni/foreign/ros2_msgs.hpp"
#include "omni/foreign/ros2_msgs_test_pattern.hpp"
#include "wait.hpp"

namespace omni::bus {
namespace {

using namespace std::chrono_literals;

template <class T>
ForeignTopic<T> topic_for(int index) {
  if constexpr (requires { T::kTypeName; } &&
                std::string_view(T::kTypeName).starts_with("px4_msgs::")) {
    return px4_out<T>("interop", "type_" + std::to_string(index));
  } else {
    return ros2_topic<T>("/interop/type_" + std::to_string(index));
  }
}

// One writer node and one reader node for all types: discovery is the slow
// part, so the types share it.
template <class... Ts>
void cross_all(Backend from, Backend to, std::uint32_t seed) {
  NodeOptions o;
  o.domain = test::test_domain();
  o.backend = from;
  Node writer_node("foreign-w", o);
  o.backend = to;
  Node reader_node("foreign-r", o);

  int index = 0;
  auto one = [&]<class T>(T*) {
    const ForeignTopic<T> topic = topic_for<T>(index++);
    auto pub = writer_node.publish(topic);
    // The node keeps the subscription after this type's turn, and a repeated
    // best-effort write may still arrive then: the slot outlives the turn.
    auto slot = std::make_shared<std::optional<T>>();
    auto& got = *slot;
    auto sub = reader_node.subscribe(topic, [slot](const T& m) { *slot = m; });
    ASSERT_TRUE(test::spin_until([&] { return pub.matched() == 1 && sub.matched() == 1; }, 15s,
                                 reader_node))
        << T::kTypeName << " on " << topic.name << " did not match";
    T sent{};
    msg::test::fill_pattern(sent, seed);
    ASSERT_FALSE(sent == T{});
    // Best-effort: repeat until one arrives.
    ASSERT_TRUE(test::spin_until(
        [&] {
          if (!got) pub.write(sent);
          return got.has_value();
        },
        10s, reader_node))
        << T::kTypeName << " did not arrive from " << to_string(from) << " to " << to_string(to);
    EXPECT_TRUE(*got == sent) << T::kTypeName << " changed between " << to_string(from) << " and "
                              << to_string(to);
  };
  (one(static_cast<Ts*>(nullptr)), ...);
}

template <class... Ts>
struct TypeList {
  static void cross(Backend from, Backend to, std::uint32_t seed) {
    cross_all<Ts...>(from, to, seed);
  }
};
using Px4 = TypeList<OMNI_FOREIGN_PX4_MSGS_TYPES>;
using Ros2 = TypeList<OMNI_FOREIGN_ROS2_MSGS_TYPES>;

TEST(ForeignInterop, Px4TypesFastDdsToCyclone) {
  Px4::cross(Backend::kFastDds, Backend::kCycloneDds, 1);
}
TEST(ForeignInterop, Px4TypesCycloneToFastDds) {
  Px4::cross(Backend::kCycloneDds, Backend::kFastDds, 2);
}
TEST(ForeignInterop, Ros2TypesBothWays) {
  Ros2::cross(Backend::kFastDds, Backend::kCycloneDds, 3);
  Ros2::cross(Backend::kCycloneDds, Backend::kFastDds, 4);
}

TEST(ForeignTopicNames, FollowPx4AndRos2Naming) {
  EXPECT_EQ(px4_topic_name("", "out", "vehicle_status_v1"), "rt/fmu/out/vehicle_status_v1");
  EXPECT_EQ(px4_topic_name("/px4_1/", "in", "actuator_motors"), "rt/px4_1/fmu/in/actuator_motors");
  EXPECT_THROW(px4_topic_name("", "sideways", "x"), std::invalid_argument);
  EXPECT_EQ(ros2_topic_name("/vrpn_mocap/drone/pose"), "rt/vrpn_mocap/drone/pose");
  EXPECT_THROW(ros2_topic_name("/"), std::invalid_argument);
  EXPECT_STREQ(px4_msgs::msg::dds_::VehicleStatus_::kTypeName,
               "px4_msgs::msg::dds_::VehicleStatus_");
  EXPECT_STREQ(geometry_msgs::msg::dds_::PoseStamped_::kTypeName,
               "geometry_msgs::msg::dds_::PoseStamped_");
}

TEST(ForeignTopicQos, MatchesPx4Bridge) {
  const auto t = px4_in<px4_msgs::msg::dds_::ActuatorMotors_>("", "actuator_motors");
  EXPECT_EQ(t.writer.reliability, Reliability::kBestEffort);
  EXPECT_EQ(t.writer.durability, Durability::kTransientLocal);
  EXPECT_EQ(t.reader.reliability, Reliability::kBestEffort);
  EXPECT_EQ(t.reader.durability, Durability::kVolatile);
}

}  // namespace
}  // namespace omni::bus
