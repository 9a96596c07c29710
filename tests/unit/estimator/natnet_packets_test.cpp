// The NatNet decoder on the real Motive 2.1 packets (values from the capture's README), on
// hand-built 3.0 and 4.1 frames, and on truncated and malformed packets.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <vector>

#include "natnet_builder.hpp"
#include "omni/estimator/natnet/motive_frame.hpp"
#include "omni/estimator/natnet/natnet_packets.hpp"

namespace omni::estimator::natnet {
namespace {

std::vector<std::uint8_t> packet(const char* name) {
  const std::string path =
      std::string(OMNI_SOURCE_DIR) + "/tests/unit/estimator/data/natnet/" + name;
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

constexpr Version kV30{3, 0};
constexpr Version kV41{4, 1};

TEST(NatNetPackets, TheRealFrameDecodesExactly) {
  const auto bytes = packet("mocapframe_packet_v3.bin");
  ASSERT_EQ(bytes.size(), 336u);
  EXPECT_EQ(message_id(bytes), kMsgFrameOfData);
  Frame f;
  ASSERT_EQ(parse_frame(bytes, kV30, f), nullptr);
  EXPECT_EQ(f.frame_number, 162734);
  EXPECT_EQ(f.marker_set_count, 0);
  EXPECT_EQ(f.other_marker_count, 5);
  ASSERT_EQ(f.rigid_body_count, 1);
  const RigidBody& b = f.bodies[0];
  EXPECT_EQ(b.id, 2);
  EXPECT_FLOAT_EQ(b.position_m[0], 0.1744466f);
  EXPECT_FLOAT_EQ(b.position_m[1], 1.4471314f);
  EXPECT_FLOAT_EQ(b.position_m[2], -0.7343040f);
  EXPECT_FLOAT_EQ(b.orientation_xyzw[0], -0.05459423f);
  EXPECT_FLOAT_EQ(b.orientation_xyzw[1], 0.5099482f);
  EXPECT_FLOAT_EQ(b.orientation_xyzw[2], 0.04370357f);
  EXPECT_FLOAT_EQ(b.orientation_xyzw[3], -0.8573577f);
  EXPECT_FLOAT_EQ(b.mean_error_m, 0.0005152203f);
  EXPECT_TRUE(b.tracking_valid);
  EXPECT_EQ(f.skeleton_count, 0);
  EXPECT_EQ(f.labeled_marker_count, 6);
  EXPECT_NEAR(f.timestamp_s, 1356.117, 5e-4);
  EXPECT_EQ(f.mid_exposure_ticks, 1416497730518u);
  EXPECT_EQ(f.data_received_ticks, 1416497745808u);
  EXPECT_EQ(f.transmit_ticks, 1416497748722u);
  EXPECT_EQ(f.find(2), &f.bodies[0]);
  EXPECT_EQ(f.find(3), nullptr);
}

TEST(NatNetPackets, TheRealFrameConvertsToTheReadmesNedPose) {
  Frame f;
  ASSERT_EQ(parse_frame(packet("mocapframe_packet_v3.bin"), kV30, f), nullptr);
  const NedPose ned = to_ned(f.bodies[0], FrameConversion{});
  EXPECT_NEAR(ned.position_ned_m.x(), 0.1744466, 1e-6);
  EXPECT_NEAR(ned.position_ned_m.y(), -0.7343040, 1e-6);
  EXPECT_NEAR(ned.position_ned_m.z(), -1.4471314, 1e-6);
  EXPECT_NEAR(ned.attitude.w(), 0.8573577, 1e-6);
  EXPECT_NEAR(ned.attitude.x(), 0.05459423, 1e-6);
  EXPECT_NEAR(ned.attitude.y(), -0.04370357, 1e-6);
  EXPECT_NEAR(ned.attitude.z(), 0.5099482, 1e-6);
  const Eigen::Vector3d ypr = ned.attitude.toRotationMatrix().eulerAngles(2, 1, 0);
  constexpr double kDeg = 180.0 / std::numbers::pi;
  EXPECT_NEAR(ypr[0] * kDeg, 61.3, 0.1);
  EXPECT_NEAR(ypr[1] * kDeg, -7.5, 0.1);
  EXPECT_NEAR(ypr[2] * kDeg, 2.8, 0.1);
}

TEST(NatNetPackets, ZUpAndYawOffsetConvertAsRotations) {
  RigidBody b;
  b.position_m = {1.0f, 2.0f, 3.0f};  // Z-up: x forward, y left, z up
  b.orientation_xyzw = {0.0f, 0.0f, std::sin(0.25f), std::cos(0.25f)};  // 0.5 rad yaw left
  const NedPose z = to_ned(b, {UpAxis::kZ, 0.0});
  EXPECT_NEAR(z.position_ned_m.x(), 1.0, 1e-6);
  EXPECT_NEAR(z.position_ned_m.y(), -2.0, 1e-6);
  EXPECT_NEAR(z.position_ned_m.z(), -3.0, 1e-6);
  // Turning left about up is a negative yaw about down.
  EXPECT_NEAR(z.attitude.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-6);
  const NedPose turned = to_ned(b, {UpAxis::kZ, std::numbers::pi / 2});
  EXPECT_NEAR(turned.position_ned_m.x(), 2.0, 1e-6);  // east of the old north becomes north
  EXPECT_NEAR(turned.position_ned_m.y(), 1.0, 1e-6);
  EXPECT_NEAR(turned.attitude.angularDistance(Eigen::Quaterniond(
                  Eigen::AngleAxisd(std::numbers::pi / 2 - 0.5, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-6);
}

// The norm Motive sent reaches the estimator's check: normalised here, a corrupt (0.5, 0, 0, 0)
// became a level attitude that no check could refuse.
TEST(NatNetPackets, AnUnnormalisedQuaternionKeepsItsNormForTheEstimatorsCheck) {
  RigidBody b;
  b.orientation_xyzw = {0.0f, 0.0f, 0.0f, 0.5f};
  for (const FrameConversion c : {FrameConversion{}, FrameConversion{UpAxis::kZ, 0.3}}) {
    EXPECT_NEAR(to_ned(b, c).attitude.norm(), 0.5, 1e-9);
  }
}

TEST(NatNetPackets, TheRealServerInfoGivesTheClockRateAndTheLatencyIsFivePointFiveMs) {
  ServerInfo info;
  ASSERT_EQ(parse_server_info(packet("serverinfo_packet_v3.bin"), info), nullptr);
  EXPECT_EQ(info.application, "Motive");
  EXPECT_EQ(info.application_version, (std::array<std::uint8_t, 4>{2, 1, 0, 0}));
  EXPECT_EQ(info.natnet.major, 3);
  EXPECT_EQ(info.natnet.minor, 0);
  EXPECT_EQ(info.clock_hz, 3312787u);
  EXPECT_EQ(info.data_port, 1511);
  EXPECT_TRUE(info.multicast);
  EXPECT_EQ(info.multicast_group, (std::array<std::uint8_t, 4>{239, 255, 42, 99}));

  Frame f;
  ASSERT_EQ(parse_frame(packet("mocapframe_packet_v3.bin"), info.natnet, f), nullptr);
  const auto latency = system_latency_s(f, info.clock_hz);
  ASSERT_TRUE(latency.has_value());
  EXPECT_NEAR(*latency, 0.00550, 0.00001);
  const auto stamp = mid_exposure_stamp_ns(f, info.clock_hz, 1'000'000'000, 100'000);
  ASSERT_TRUE(stamp.has_value());
  EXPECT_NEAR(static_cast<double>(*stamp), 1e9 - 5.495e6 - 1e5, 1e3);
  EXPECT_FALSE(system_latency_s(f, 0).has_value());
}

TEST(NatNetPackets, TheRealModelDefinitionsNameTheRigidBody) {
  ModelDefs defs;
  ASSERT_EQ(parse_model_defs(packet("modeldef_packet_v3.bin"), kV30, defs), nullptr);
  EXPECT_EQ(defs.dataset_count, 3);
  ASSERT_EQ(defs.rigid_bodies.size(), 1u);
  EXPECT_EQ(defs.rigid_bodies[0].name, "RaceQuad");
  EXPECT_EQ(defs.rigid_bodies[0].id, 2);
  EXPECT_EQ(defs.rigid_bodies[0].parent_id, -1);
  EXPECT_EQ(defs.rigid_bodies[0].marker_count, 5);
  EXPECT_EQ(defs.marker_sets, (std::vector<std::string>{"RaceQuad", "all"}));
}

TEST(NatNetPackets, OurConnectRequestHasTheLayoutOfTheCapturedOne) {
  const auto captured = packet("connect_packet_v3.bin");
  const auto ours = connect_request(kV30);
  ASSERT_EQ(ours.size(), captured.size());
  EXPECT_TRUE(std::equal(ours.begin(), ours.begin() + 4, captured.begin()));
  EXPECT_TRUE(std::equal(ours.end() - 8, ours.end(), captured.end() - 8));
  EXPECT_EQ(message_id(packet("discovery_packet_v3.bin")), 14);
}

TEST(NatNetPackets, HandBuiltFramesDecodeIn30And41) {
  const std::vector<test::BuiltBody> bodies = {
      {4, {0.5f, 1.0f, -2.0f}, {0.0f, 0.0f, 0.0f, 1.0f}, 0.001f, true},
      {9, {1.5f, 0.25f, 3.0f}, {0.5f, 0.5f, 0.5f, 0.5f}, 0.002f, false}};
  for (const bool v41 : {false, true}) {
    const auto bytes = test::build_frame(v41, 1234, bodies, 1000, 19204);
    Frame f;
    ASSERT_EQ(parse_frame(bytes, v41 ? kV41 : kV30, f), nullptr) << "4.1: " << v41;
    EXPECT_EQ(f.frame_number, 1234);
    EXPECT_EQ(f.marker_set_count, 1);
    EXPECT_EQ(f.other_marker_count, 1);
    ASSERT_EQ(f.rigid_body_count, 2);
    EXPECT_EQ(f.bodies[1].id, 9);
    EXPECT_FLOAT_EQ(f.bodies[1].position_m[1], 0.25f);
    EXPECT_FLOAT_EQ(f.bodies[1].orientation_xyzw[3], 0.5f);
    EXPECT_TRUE(f.bodies[0].tracking_valid);
    EXPECT_FALSE(f.bodies[1].tracking_valid);
    EXPECT_EQ(f.skeleton_count, 1);
    EXPECT_EQ(f.labeled_marker_count, 2);
    EXPECT_DOUBLE_EQ(f.timestamp_s, 12.5);
    EXPECT_EQ(f.mid_exposure_ticks, 1000u);
    EXPECT_EQ(f.data_received_ticks, 1010u);
    EXPECT_EQ(f.transmit_ticks, 19204u);
    // Read with the other version's layout, the same bytes must not decode to these values.
    Frame g;
    const char* why = parse_frame(bytes, v41 ? kV30 : kV41, g);
    EXPECT_TRUE(why != nullptr || g.transmit_ticks != 19204u || g.rigid_body_count != 2);
  }
}

TEST(NatNetPackets, TheSelectedBodyIsKeptWhereverItSitsInTheFrame) {
  std::vector<test::BuiltBody> bodies;
  const auto many = static_cast<std::int32_t>(Frame::kMaxRigidBodies) + 8;
  for (std::int32_t i = 0; i < many; ++i) {
    const float x = static_cast<float>(i);
    bodies.push_back({100 + i, {x, 1.0f, 2.0f}, {0.0f, 0.0f, 0.0f, 1.0f}, 0.001f, true});
  }
  const std::int32_t last = 100 + many - 1;
  for (const bool v41 : {false, true}) {
    const auto bytes = test::build_frame(v41, 7, bodies, 1000, 19204);
    Frame f;
    ASSERT_EQ(parse_frame(bytes, v41 ? kV41 : kV30, f), nullptr);
    EXPECT_EQ(f.rigid_body_count, many);
    EXPECT_EQ(f.find(last), nullptr) << "only the array is kept when nothing is selected";
    ASSERT_EQ(parse_frame(bytes, v41 ? kV41 : kV30, f, last), nullptr);
    const RigidBody* b = f.find(last);
    ASSERT_NE(b, nullptr) << "4.1: " << v41;
    EXPECT_FLOAT_EQ(b->position_m[0], static_cast<float>(many - 1));
    ASSERT_NE(f.find(105), nullptr);
    EXPECT_FLOAT_EQ(f.find(105)->position_m[0], 5.0f);
    // A frame without it forgets the last one's.
    const auto fewer = test::build_frame(
        v41, 8, std::vector<test::BuiltBody>(bodies.begin(), bodies.end() - 1), 1000, 19204);
    ASSERT_EQ(parse_frame(fewer, v41 ? kV41 : kV30, f, last), nullptr);
    EXPECT_EQ(f.find(last), nullptr);
  }
}

TEST(NatNetPackets, AVersionIsMajorDotMinorFrom30To4x) {
  EXPECT_EQ(parse_version("3.0"), kV30);
  EXPECT_EQ(parse_version("4.1"), kV41);
  EXPECT_EQ(parse_version("4.2"), (Version{4, 2}));
  for (const char* bad :
       {"", "4", "4.", ".1", "2.9", "5.0", "4.1.0", "4.x", "-4.1", "4.256", " 4.1", "4.1 "}) {
    EXPECT_FALSE(parse_version(bad).has_value()) << "'" << bad << "'";
  }
}

TEST(NatNetPackets, EveryTruncationOfTheRealFrameIsRefused) {
  const auto full = packet("mocapframe_packet_v3.bin");
  // Cut off after the transmit stamp is as short as a frame may be and still decode.
  constexpr std::size_t kShortestComplete = 336 - 2 - 4;
  for (std::size_t n = 0; n < full.size(); ++n) {
    std::vector<std::uint8_t> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    Frame f;
    EXPECT_NE(parse_frame(cut, kV30, f), nullptr) << "header claims more, cut at " << n;
    if (n >= 4) {  // the same cut with its header telling the truth
      const auto payload = static_cast<std::uint16_t>(n - 4);
      std::memcpy(cut.data() + 2, &payload, 2);
      const char* why = parse_frame(cut, kV30, f);
      if (n < kShortestComplete) {
        EXPECT_NE(why, nullptr) << "cut at " << n;
      }
    }
  }
  ServerInfo info;
  const auto si = packet("serverinfo_packet_v3.bin");
  for (std::size_t n = 0; n < si.size(); ++n) {
    std::vector<std::uint8_t> cut(si.begin(), si.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_NE(parse_server_info(cut, info), nullptr) << n;
  }
  ModelDefs defs;
  const auto md = packet("modeldef_packet_v3.bin");
  for (std::size_t n = 0; n < md.size(); ++n) {
    std::vector<std::uint8_t> cut(md.begin(), md.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_NE(parse_model_defs(cut, kV30, defs), nullptr) << n;
  }
}

TEST(NatNetPackets, MalformedCountsAndWrongMessagesAreRefused) {
  Frame f;
  auto bytes = packet("mocapframe_packet_v3.bin");
  EXPECT_NE(parse_frame(packet("serverinfo_packet_v3.bin"), kV30, f), nullptr);
  EXPECT_NE(parse_frame(bytes, Version{2, 9}, f), nullptr);
  // Rigid body count (after frame number, marker sets, 5 other markers) set negative, then huge.
  const std::size_t rb_count_at = 4 + 4 + 4 + 4 + 5 * 12;
  for (const std::int32_t bad : {-1, 1 << 30, 9}) {
    auto copy = bytes;
    std::memcpy(copy.data() + rb_count_at, &bad, 4);
    EXPECT_NE(parse_frame(copy, kV30, f), nullptr) << bad;
  }
  // A 4.1 frame whose rigid body section claims more bytes than the packet holds.
  auto v41 = test::build_frame(true, 1, {{1, {0, 0, 0}, {0, 0, 0, 1}, 0, true}}, 1, 2);
  const std::size_t size_at = 4 + 4 + 4 + 4 + (5 + 4 + 6 * 4) + 4 + 4 + 12 + 4;
  const std::int32_t huge = 60000;
  std::memcpy(v41.data() + size_at, &huge, 4);
  EXPECT_NE(parse_frame(v41, kV41, f), nullptr);
}

}  // namespace
}  // namespace omni::estimator::natnet
