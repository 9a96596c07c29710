#ifndef OMNI_TESTS_UNIT_ESTIMATOR_NATNET_BUILDER_HPP
#define OMNI_TESTS_UNIT_ESTIMATOR_NATNET_BUILDER_HPP

// Hand-built NatNet frames of data, written field by field from the protocol description
// (3.x layout; 4.1 adds a byte count after each section count and an asset section), so the
// decoder can be checked on versions the captured packets do not cover.

#include <cstdint>
#include <cstring>
#include <vector>

namespace omni::test {

class PacketWriter {
 public:
  template <class T>
  void put(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void put_cstring(const char* s) { bytes.insert(bytes.end(), s, s + std::strlen(s) + 1); }
  std::size_t mark() const { return bytes.size(); }
  // Writes a placeholder size, returns where it is; close() fills it with the bytes since.
  std::size_t open_size() {
    put<std::int32_t>(0);
    return bytes.size();
  }
  void close(std::size_t at) {
    const auto n = static_cast<std::int32_t>(bytes.size() - at);
    std::memcpy(bytes.data() + at - 4, &n, 4);
  }
  std::vector<std::uint8_t> bytes;
};

struct BuiltBody {
  std::int32_t id;
  float pos[3];
  float quat_xyzw[4];
  float error;
  bool valid;
};

// A frame with one marker set of two markers, one other marker, the given bodies, a
// skeleton with one body, (4.1) one asset, two labeled markers, a force plate and a device.
inline std::vector<std::uint8_t> build_frame(bool v41, std::int32_t frame_number,
                                             const std::vector<BuiltBody>& bodies,
                                             std::uint64_t mid, std::uint64_t transmit) {
  PacketWriter w;
  w.put<std::uint16_t>(7);
  w.put<std::uint16_t>(0);  // payload size, filled below
  w.put<std::int32_t>(frame_number);
  auto sized = [&](auto&& body) {
    if (!v41) {
      body();
      return;
    }
    const std::size_t at = w.open_size();
    body();
    w.close(at);
  };
  auto write_body = [&](const BuiltBody& b) {
    w.put<std::int32_t>(b.id);
    for (float v : b.pos) w.put<float>(v);
    for (float v : b.quat_xyzw) w.put<float>(v);
    w.put<float>(b.error);
    w.put<std::int16_t>(b.valid ? 1 : 0);
  };
  w.put<std::int32_t>(1);  // marker sets
  sized([&] {
    w.put_cstring("quad");
    w.put<std::int32_t>(2);
    for (int i = 0; i < 6; ++i) w.put<float>(0.1f * static_cast<float>(i));
  });
  w.put<std::int32_t>(1);  // other markers
  sized([&] {
    for (int i = 0; i < 3; ++i) w.put<float>(9.0f);
  });
  w.put<std::int32_t>(static_cast<std::int32_t>(bodies.size()));
  sized([&] {
    for (const auto& b : bodies) write_body(b);
  });
  w.put<std::int32_t>(1);  // skeletons
  sized([&] {
    w.put<std::int32_t>(77);
    w.put<std::int32_t>(1);
    write_body({99, {1, 2, 3}, {0, 0, 0, 1}, 0.0f, true});
  });
  if (v41) {
    w.put<std::int32_t>(1);  // assets: contents opaque to the decoder
    sized([&] {
      for (int i = 0; i < 5; ++i) w.put<std::int32_t>(-1);
    });
  }
  w.put<std::int32_t>(2);  // labeled markers
  sized([&] {
    for (int i = 0; i < 2; ++i) {
      w.put<std::int32_t>(i);
      for (int k = 0; k < 3; ++k) w.put<float>(1.0f);
      w.put<float>(0.02f);
      w.put<std::int16_t>(0);
      w.put<float>(0.0001f);
    }
  });
  for (int kind = 0; kind < 2; ++kind) {  // one force plate, one device: 2 channels of 3 frames
    w.put<std::int32_t>(1);
    sized([&] {
      w.put<std::int32_t>(5);
      w.put<std::int32_t>(2);
      for (int c = 0; c < 2; ++c) {
        w.put<std::int32_t>(3);
        for (int f = 0; f < 3; ++f) w.put<float>(0.5f);
      }
    });
  }
  w.put<std::uint32_t>(0);  // timecode
  w.put<std::uint32_t>(0);
  w.put<double>(12.5);
  w.put<std::uint64_t>(mid);
  w.put<std::uint64_t>(mid + 10);
  w.put<std::uint64_t>(transmit);
  if (v41) {
    w.put<std::uint32_t>(1000);  // precision timestamp, seconds and fraction
    w.put<std::uint32_t>(5);
  }
  w.put<std::int16_t>(0);  // frame params
  w.put<std::int32_t>(0);  // end of data
  const auto n = static_cast<std::uint16_t>(w.bytes.size() - 4);
  std::memcpy(w.bytes.data() + 2, &n, 2);
  return w.bytes;
}

}  // namespace omni::test

#endif
