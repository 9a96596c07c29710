// NatNetDecoder on the captured stream (server info, model definitions, a frame), and the UDP
// client receiving it over loopback.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <iterator>
#include <mutex>
#include <thread>
#include <vector>

#include "natnet_builder.hpp"
#include "omni/estimator/natnet/natnet_client.hpp"
#include "omni/estimator/natnet/natnet_decoder.hpp"

namespace omni::estimator::natnet {
namespace {

std::vector<std::uint8_t> packet(const char* name) {
  const std::string path =
      std::string(OMNI_SOURCE_DIR) + "/tests/unit/estimator/data/natnet/" + name;
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

constexpr std::uint64_t kArrival = 5'000'000'000;

TEST(NatNetDecoder, SelectsByNameStampsAtMidExposureAndConvertsToNed) {
  DecoderConfig cfg;
  cfg.rigid_body_name = "RaceQuad";
  NatNetDecoder dec(cfg);
  const char* why = nullptr;
  // Before the server info the clock rate is unknown, before the model defs the name is.
  EXPECT_FALSE(dec.handle(packet("mocapframe_packet_v3.bin"), kArrival, 3, &why).has_value());
  EXPECT_EQ(dec.counters().body_absent, 1u);
  EXPECT_FALSE(dec.satisfied());
  EXPECT_FALSE(dec.handle(packet("modeldef_packet_v3.bin"), kArrival, 3).has_value());
  EXPECT_EQ(dec.selected_id(), 2);
  EXPECT_FALSE(dec.satisfied()) << "the clock rate is still to be asked for";
  EXPECT_FALSE(dec.handle(packet("mocapframe_packet_v3.bin"), kArrival, 3, &why).has_value());
  EXPECT_EQ(dec.counters().unstamped, 1u) << why;
  EXPECT_FALSE(dec.handle(packet("serverinfo_packet_v3.bin"), kArrival, 3).has_value());
  EXPECT_EQ(dec.clock_hz(), 3312787u);
  EXPECT_TRUE(dec.satisfied());

  const auto pose = dec.handle(packet("mocapframe_packet_v3.bin"), kArrival, 3);
  ASSERT_TRUE(pose.has_value());
  EXPECT_EQ(pose->hdr.clock_id, 3u);
  EXPECT_EQ(pose->hdr.seq, 1u);
  EXPECT_EQ(pose->rigid_body_id, 2);
  EXPECT_EQ(pose->source, msg::MOCAP_SOURCE_NATNET);
  EXPECT_TRUE(pose->tracking_valid);
  // 18204 ticks at 3,312,787 Hz before arrival.
  EXPECT_NEAR(static_cast<double>(kArrival - pose->hdr.stamp_ns), 5.495e6, 2e3);
  EXPECT_NEAR(pose->position_ned_m[1], -0.7343040, 1e-6);
  EXPECT_NEAR(pose->position_ned_m[2], -1.4471314, 1e-6);
  EXPECT_NEAR(pose->attitude_wxyz[0], 0.8573577, 1e-6);
  EXPECT_NEAR(pose->attitude_wxyz[3], 0.5099482, 1e-6);
  EXPECT_NEAR(pose->mean_error_m, 0.0005152203, 1e-9);
}

TEST(NatNetDecoder, AnIdNotInTheFrameGivesNoPoseAndGarbageIsCounted) {
  DecoderConfig cfg;
  cfg.rigid_body_id = 7;
  cfg.clock_hz = 3312787;
  NatNetDecoder dec(cfg);
  EXPECT_FALSE(dec.handle(packet("mocapframe_packet_v3.bin"), kArrival, 1).has_value());
  EXPECT_EQ(dec.counters().body_absent, 1u);
  auto bad = packet("mocapframe_packet_v3.bin");
  bad.resize(100);
  EXPECT_FALSE(dec.handle(bad, kArrival, 1).has_value());
  EXPECT_EQ(dec.counters().malformed, 1u);
  EXPECT_THROW(NatNetDecoder(DecoderConfig{}), std::invalid_argument);
}

TEST(NatNetDecoder, AListenerToldTheVersionDecodesMotive31FramesWithoutServerInfo) {
  const auto frame = test::build_frame(
      true, 1, {{5, {0.5f, 1.0f, -2.0f}, {0.0f, 0.0f, 0.0f, 1.0f}, 0.001f, true}}, 1000, 19204);
  DecoderConfig cfg;
  cfg.rigid_body_id = 5;
  cfg.clock_hz = 1'000'000;
  NatNetDecoder guessing(cfg);
  EXPECT_FALSE(guessing.handle(frame, kArrival, 1).has_value());
  EXPECT_EQ(guessing.counters().malformed, 1u) << "read as 3.0, a 4.1 frame does not decode";

  cfg.version = Version{4, 1};
  NatNetDecoder told(cfg);
  const auto pose = told.handle(frame, kArrival, 1);
  ASSERT_TRUE(pose.has_value());
  EXPECT_EQ(pose->rigid_body_id, 5);
  EXPECT_NEAR(pose->position_ned_m[0], 0.5, 1e-6);
  // (19204 - 1000) ticks at 1 MHz before arrival.
  EXPECT_NEAR(static_cast<double>(kArrival - pose->hdr.stamp_ns), 18.204e6, 1e3);
}

TEST(NatNetClient, ReceivesUnicastDatagramsOnItsDataPort) {
  ClientConfig cfg;
  cfg.multicast_group = "";  // unicast
  cfg.interface_address = "127.0.0.1";
  cfg.data_port = 0;  // any free port
  std::mutex m;
  std::vector<std::vector<std::uint8_t>> got;
  NatNetClient client(cfg, [&](std::span<const std::uint8_t> d, std::uint64_t) {
    std::lock_guard<std::mutex> lock(m);
    got.emplace_back(d.begin(), d.end());
  });
  client.start();
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(client.bound_data_port());
  inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  const auto frame = packet("mocapframe_packet_v3.bin");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    sendto(fd, frame.data(), frame.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::lock_guard<std::mutex> lock(m);
    if (!got.empty()) break;
  }
  close(fd);
  client.stop();
  std::lock_guard<std::mutex> lock(m);
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.front(), frame);
}

TEST(NatNetClient, ABadAddressIsRefusedNamingTheSetting) {
  ClientConfig cfg;
  cfg.multicast_group = "not-an-address";
  cfg.data_port = 0;
  try {
    NatNetClient client(cfg, [](std::span<const std::uint8_t>, std::uint64_t) {});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("natnet.multicast_group"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace omni::estimator::natnet
