#ifndef OMNI_ESTIMATOR_NATNET_NATNET_PACKETS_HPP
#define OMNI_ESTIMATOR_NATNET_NATNET_PACKETS_HPP

// Decoders for the OptiTrack NatNet packets the estimator needs, read straight off the UDP
// payload (little-endian, `uint16 message_id, uint16 payload_bytes`, then the payload):
//   - server info (1): the server's NatNet version, high-resolution clock rate, data port and
//     multicast group;
//   - model definitions (5): rigid-body names and ids, to select a body by name;
//   - frame of data (7): rigid-body poses, tracking-valid flags and the frame's camera
//     mid-exposure / data-received / transmit timestamps.
// NatNet 3.0 to 4.x are understood; 4.1 and later put a byte count after each section's count,
// and add an asset section, which is skipped by that count.
//
// Every read is bounds-checked against the datagram: a truncated, malformed or hostile packet
// is refused with a reason, never read past its end. Frame decoding allocates nothing (the
// rigid bodies land in a fixed array; bodies beyond it are counted and skipped, except the one
// the caller selects, which is kept wherever it sits in the frame).
//
// Limits: NatNet 2.x is refused (Motive 2.0 and later stream 3.0 or newer); model definitions
// of 3.x can only be walked through marker sets and rigid bodies (other descriptions carry no
// size before 4.1), so a rigid body listed after a skeleton there is not found by name.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace omni::estimator::natnet {

inline constexpr std::uint16_t kMsgConnect = 0;
inline constexpr std::uint16_t kMsgServerInfo = 1;
inline constexpr std::uint16_t kMsgRequestModelDef = 4;
inline constexpr std::uint16_t kMsgModelDef = 5;
inline constexpr std::uint16_t kMsgFrameOfData = 7;
inline constexpr std::uint16_t kMsgKeepAlive = 10;

struct Version {
  std::uint8_t major = 3;
  std::uint8_t minor = 0;
  // 4.1 and later carry a byte count after each section count.
  bool has_section_sizes() const { return major > 4 || (major == 4 && minor >= 1); }
  bool operator==(const Version&) const = default;
};

// "MAJOR.MINOR" as Motive's streaming pane shows it (3.0, 4.0, 4.1); nullopt if it is not that
// or not a version this decoder reads (3.0 to 4.x).
std::optional<Version> parse_version(std::string_view text);

struct RigidBody {
  std::int32_t id = 0;
  std::array<float, 3> position_m{};        // Motive's frame
  std::array<float, 4> orientation_xyzw{};  // Motive's order: x, y, z, w
  float mean_error_m = 0.0f;
  bool tracking_valid = false;
};

struct Frame {
  static constexpr std::size_t kMaxRigidBodies = 32;
  std::int32_t frame_number = 0;
  std::int32_t marker_set_count = 0;
  std::int32_t other_marker_count = 0;
  std::int32_t rigid_body_count = 0;  // as sent; at most kMaxRigidBodies are in `bodies`
  std::array<RigidBody, kMaxRigidBodies> bodies{};
  // A scene of many bodies can put the one flown past the array.
  std::optional<RigidBody> selected;
  std::int32_t skeleton_count = 0;
  std::int32_t labeled_marker_count = 0;
  double timestamp_s = 0.0;
  std::uint64_t mid_exposure_ticks = 0;
  std::uint64_t data_received_ticks = 0;
  std::uint64_t transmit_ticks = 0;

  std::size_t stored_bodies() const;
  const RigidBody* find(std::int32_t id) const;
};

struct ServerInfo {
  std::string application;
  std::array<std::uint8_t, 4> application_version{};
  Version natnet;
  std::array<std::uint8_t, 4> natnet_version{};
  std::uint64_t clock_hz = 0;
  std::uint16_t data_port = 0;
  bool multicast = false;
  std::array<std::uint8_t, 4> multicast_group{};
};

struct RigidBodyDef {
  std::string name;
  std::int32_t id = 0;
  std::int32_t parent_id = -1;
  std::int32_t marker_count = 0;
};

struct ModelDefs {
  std::vector<RigidBodyDef> rigid_bodies;
  std::vector<std::string> marker_sets;
  std::int32_t dataset_count = 0;
};

// The message id of a packet, or -1 when it is shorter than its header says.
int message_id(std::span<const std::uint8_t> packet);

// Each returns nullptr on success, else a static reason; `out` is then unspecified.
// `select_id` (>= 0) names a body to keep in `out.selected` wherever it is in the frame.
const char* parse_frame(std::span<const std::uint8_t> packet, Version version, Frame& out,
                        std::int32_t select_id = -1);
const char* parse_server_info(std::span<const std::uint8_t> packet, ServerInfo& out);
const char* parse_model_defs(std::span<const std::uint8_t> packet, Version version, ModelDefs& out);

// The client's hello and requests, as Motive expects them on its command port.
std::vector<std::uint8_t> connect_request(Version version);
std::vector<std::uint8_t> model_def_request();
std::vector<std::uint8_t> keep_alive();

}  // namespace omni::estimator::natnet

#endif  // OMNI_ESTIMATOR_NATNET_NATNET_PACKETS_HPP
