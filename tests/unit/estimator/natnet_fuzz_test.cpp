// Fuzzing the NatNet decoders: a million random, mutated and truncated datagrams through every
// decoder and version. Built with AddressSanitizer (see CMakeLists.txt) so that any read past
// a datagram, which is sized exactly on the heap, aborts the test.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "natnet_builder.hpp"
#include "omni/estimator/natnet/natnet_packets.hpp"

namespace omni::estimator::natnet {
namespace {

std::vector<std::uint8_t> packet(const char* name) {
  const std::string path =
      std::string(OMNI_SOURCE_DIR) + "/tests/unit/estimator/data/natnet/" + name;
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(NatNetFuzz, AMillionHostileDatagramsNeitherCrashNorReadOutOfBounds) {
  std::vector<std::vector<std::uint8_t>> seeds = {
      packet("mocapframe_packet_v3.bin"), packet("serverinfo_packet_v3.bin"),
      packet("modeldef_packet_v3.bin"),
      test::build_frame(true, 5, {{1, {0, 0, 0}, {0, 0, 0, 1}, 0, true}}, 10, 20),
      test::build_frame(false, 5, {{1, {0, 0, 0}, {0, 0, 0, 1}, 0, true}}, 10, 20)};
  for (const auto& s : seeds) ASSERT_GT(s.size(), 100u);
  const Version versions[] = {{3, 0}, {3, 1}, {4, 0}, {4, 1}, {4, 2}};
  std::mt19937_64 rng(20261213);
  std::uint64_t decoded = 0;
  constexpr int kIterations = 1'000'000;
  Frame frame;
  ServerInfo info;
  ModelDefs defs;
  for (int i = 0; i < kIterations; ++i) {
    std::vector<std::uint8_t> buf;
    const auto& seed = seeds[rng() % seeds.size()];
    switch (rng() % 4) {
      case 0: {  // random bytes behind a plausible header
        buf.resize(rng() % 400);
        for (auto& b : buf) b = static_cast<std::uint8_t>(rng());
        if (buf.size() >= 4) {
          const std::uint16_t ids[] = {1, 5, 7};
          const std::uint16_t id = ids[rng() % 3];
          const auto len = static_cast<std::uint16_t>(buf.size() - 4);
          std::memcpy(buf.data(), &id, 2);
          std::memcpy(buf.data() + 2, &len, 2);
        }
        break;
      }
      case 1: {  // a real or built packet with a few bytes changed
        buf = seed;
        const int flips = 1 + static_cast<int>(rng() % 8);
        for (int k = 0; k < flips; ++k)
          buf[4 + rng() % (buf.size() - 4)] = static_cast<std::uint8_t>(rng());
        break;
      }
      case 2: {  // truncated, header unchanged or made consistent
        buf.assign(seed.begin(), seed.begin() + static_cast<std::ptrdiff_t>(rng() % seed.size()));
        if (buf.size() >= 4 && (rng() & 1)) {
          const auto len = static_cast<std::uint16_t>(buf.size() - 4);
          std::memcpy(buf.data() + 2, &len, 2);
        }
        break;
      }
      default: {  // a count or size field overwritten with an extreme value
        buf = seed;
        const std::int32_t extremes[] = {-1,    0x7fffffff, static_cast<std::int32_t>(0x80000000),
                                         65535, 1 << 20,    3};
        const std::size_t at = 4 + (rng() % ((buf.size() - 8) / 4)) * 4;
        std::memcpy(buf.data() + at, &extremes[rng() % 6], 4);
        break;
      }
    }
    // Exactly sized, on the heap: one byte past the end is a redzone for ASan.
    std::vector<std::uint8_t> exact(buf.begin(), buf.end());
    exact.shrink_to_fit();
    const Version v = versions[rng() % 5];
    message_id(exact);
    if (parse_frame(exact, v, frame) == nullptr) ++decoded;
    parse_server_info(exact, info);
    parse_model_defs(exact, v, defs);
  }
  // Some of the mutated frames must still decode, or the fuzzer only tested the header check.
  EXPECT_GT(decoded, 1000u);
}

}  // namespace
}  // namespace omni::estimator::natnet
