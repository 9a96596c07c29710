#include "omni/estimator/natnet/natnet_packets.hpp"

#include <charconv>
#include <cstring>

#include "byte_reader.hpp"

namespace omni::estimator::natnet {
namespace {

// On-wire sizes of NatNet 3.x records.
constexpr std::size_t kRigidBodyBytes = 4 + 12 + 16 + 4 + 2;
constexpr std::size_t kLabeledMarkerBytes = 4 + 12 + 4 + 2 + 4;
constexpr std::size_t kMarkerBytes = 12;

// True when `count` records of at least `each` bytes can still be in the packet: a hostile
// count is refused before any loop runs on it.
bool plausible(std::int32_t count, std::size_t each, const ByteReader& r) {
  return count >= 0 && static_cast<std::size_t>(count) <= r.remaining() / each;
}

// The payload of a packet with the expected message id, or a reason.
const char* open_payload(std::span<const std::uint8_t> packet, std::uint16_t expected,
                         std::span<const std::uint8_t>& payload) {
  ByteReader r(packet);
  const auto id = r.read<std::uint16_t>();
  const auto bytes = r.read<std::uint16_t>();
  if (!r.ok()) return "shorter than a NatNet header";
  if (id != expected) return "unexpected message id";
  if (bytes > r.remaining()) return "truncated: shorter than its payload size";
  payload = packet.subspan(4, bytes);
  return nullptr;
}

// Reads a 4.1+ section byte count and skips the section by it.
bool skip_sized_section(ByteReader& r) {
  const auto size = r.read<std::int32_t>();
  return r.ok() && size >= 0 && r.skip(static_cast<std::size_t>(size));
}

// Force plates and devices share a layout: id, channel count, per channel a frame count and
// that many floats.
bool skip_channel_records(ByteReader& r, std::int32_t count) {
  for (std::int32_t i = 0; i < count && r.ok(); ++i) {
    r.read<std::int32_t>();
    const auto channels = r.read<std::int32_t>();
    if (!plausible(channels, 4, r)) return false;
    for (std::int32_t c = 0; c < channels && r.ok(); ++c) {
      const auto frames = r.read<std::int32_t>();
      if (!plausible(frames, 4, r)) return false;
      r.skip(static_cast<std::size_t>(frames) * 4);
    }
  }
  return r.ok();
}

void write_u16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v & 0xff));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
}

}  // namespace

std::size_t Frame::stored_bodies() const {
  return rigid_body_count < 0
             ? 0
             : std::min<std::size_t>(static_cast<std::size_t>(rigid_body_count), kMaxRigidBodies);
}

const RigidBody* Frame::find(std::int32_t id) const {
  for (std::size_t i = 0; i < stored_bodies(); ++i) {
    if (bodies[i].id == id) return &bodies[i];
  }
  if (selected && selected->id == id) return &*selected;
  return nullptr;
}

std::optional<Version> parse_version(std::string_view text) {
  const auto dot = text.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  const auto number = [](std::string_view digits) -> std::optional<unsigned> {
    unsigned v = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (digits.empty() || ec != std::errc{} || end != digits.data() + digits.size() || v > 255)
      return std::nullopt;
    return v;
  };
  const auto major = number(text.substr(0, dot));
  const auto minor = number(text.substr(dot + 1));
  if (!major || !minor || *major < 3 || *major > 4) return std::nullopt;
  return Version{static_cast<std::uint8_t>(*major), static_cast<std::uint8_t>(*minor)};
}

int message_id(std::span<const std::uint8_t> packet) {
  ByteReader r(packet);
  const auto id = r.read<std::uint16_t>();
  const auto bytes = r.read<std::uint16_t>();
  if (!r.ok() || bytes > r.remaining()) return -1;
  return id;
}

const char* parse_frame(std::span<const std::uint8_t> packet, Version version, Frame& out,
                        std::int32_t select_id) {
  std::span<const std::uint8_t> payload;
  if (const char* why = open_payload(packet, kMsgFrameOfData, payload)) return why;
  if (version.major < 3) return "NatNet before 3.0 is not supported";
  const bool sized = version.has_section_sizes();
  out.selected.reset();
  ByteReader r(payload);
  out.frame_number = r.read<std::int32_t>();

  out.marker_set_count = r.read<std::int32_t>();
  if (!plausible(out.marker_set_count, 1 + 4, r)) return "bad marker set count";
  if (sized) {
    if (!skip_sized_section(r)) return "bad marker set section size";
  } else {
    for (std::int32_t i = 0; i < out.marker_set_count && r.ok(); ++i) {
      if (!r.read_cstring(nullptr)) return "bad marker set name";
      const auto markers = r.read<std::int32_t>();
      if (!plausible(markers, kMarkerBytes, r)) return "bad marker count";
      r.skip(static_cast<std::size_t>(markers) * kMarkerBytes);
    }
  }

  out.other_marker_count = r.read<std::int32_t>();
  if (!plausible(out.other_marker_count, kMarkerBytes, r)) return "bad other marker count";
  if (sized) {
    if (!skip_sized_section(r)) return "bad other marker section size";
  } else {
    r.skip(static_cast<std::size_t>(out.other_marker_count) * kMarkerBytes);
  }

  out.rigid_body_count = r.read<std::int32_t>();
  if (!plausible(out.rigid_body_count, kRigidBodyBytes, r)) return "bad rigid body count";
  std::size_t section_end = 0;
  if (sized) {
    const auto size = r.read<std::int32_t>();
    if (!r.ok() || size < 0 || static_cast<std::size_t>(size) > r.remaining()) {
      return "bad rigid body section size";
    }
    section_end = r.offset() + static_cast<std::size_t>(size);
  }
  for (std::int32_t i = 0; i < out.rigid_body_count && r.ok(); ++i) {
    RigidBody body;
    body.id = r.read<std::int32_t>();
    for (float& v : body.position_m) v = r.read<float>();
    for (float& v : body.orientation_xyzw) v = r.read<float>();
    body.mean_error_m = r.read<float>();
    body.tracking_valid = (r.read<std::int16_t>() & 0x01) != 0;
    if (static_cast<std::size_t>(i) < Frame::kMaxRigidBodies) {
      out.bodies[static_cast<std::size_t>(i)] = body;
    } else if (select_id >= 0 && body.id == select_id && r.ok()) {
      out.selected = body;
    }
  }
  if (!r.ok()) return "truncated in the rigid bodies";
  if (sized && !r.seek(section_end)) return "rigid bodies overrun their section size";

  out.skeleton_count = r.read<std::int32_t>();
  if (!plausible(out.skeleton_count, 8, r)) return "bad skeleton count";
  if (sized) {
    if (!skip_sized_section(r)) return "bad skeleton section size";
  } else {
    for (std::int32_t i = 0; i < out.skeleton_count && r.ok(); ++i) {
      r.read<std::int32_t>();
      const auto bodies = r.read<std::int32_t>();
      if (!plausible(bodies, kRigidBodyBytes, r)) return "bad skeleton rigid body count";
      r.skip(static_cast<std::size_t>(bodies) * kRigidBodyBytes);
    }
  }

  if (sized) {  // assets (Motive 3.1 / NatNet 4.1)
    const auto assets = r.read<std::int32_t>();
    if (!plausible(assets, 1, r) || !skip_sized_section(r)) return "bad asset section";
  }

  out.labeled_marker_count = r.read<std::int32_t>();
  if (!plausible(out.labeled_marker_count, kLabeledMarkerBytes, r)) {
    return "bad labeled marker count";
  }
  if (sized) {
    if (!skip_sized_section(r)) return "bad labeled marker section size";
  } else {
    r.skip(static_cast<std::size_t>(out.labeled_marker_count) * kLabeledMarkerBytes);
  }

  for (const char* what : {"force plate", "device"}) {
    const auto count = r.read<std::int32_t>();
    if (!plausible(count, 8, r))
      return what[0] == 'f' ? "bad force plate count" : "bad device count";
    const bool skipped = sized ? skip_sized_section(r) : skip_channel_records(r, count);
    if (!skipped) return what[0] == 'f' ? "bad force plate data" : "bad device data";
  }

  r.read<std::uint32_t>();  // SMPTE timecode
  r.read<std::uint32_t>();  // and subframe
  out.timestamp_s = r.read<double>();
  out.mid_exposure_ticks = r.read<std::uint64_t>();
  out.data_received_ticks = r.read<std::uint64_t>();
  out.transmit_ticks = r.read<std::uint64_t>();
  if (!r.ok()) return "truncated before the timestamps";
  return nullptr;
}

const char* parse_server_info(std::span<const std::uint8_t> packet, ServerInfo& out) {
  std::span<const std::uint8_t> payload;
  if (const char* why = open_payload(packet, kMsgServerInfo, payload)) return why;
  ByteReader r(payload);
  if (!r.read_fixed_string(&out.application, 256)) return "truncated in the application name";
  for (auto& b : out.application_version) b = r.read<std::uint8_t>();
  for (auto& b : out.natnet_version) b = r.read<std::uint8_t>();
  if (!r.ok()) return "truncated in the versions";
  out.natnet.major = out.natnet_version[0];
  out.natnet.minor = out.natnet_version[1];
  if (out.natnet.major >= 3) {
    out.clock_hz = r.read<std::uint64_t>();
    out.data_port = r.read<std::uint16_t>();
    out.multicast = r.read<std::uint8_t>() != 0;
    for (auto& b : out.multicast_group) b = r.read<std::uint8_t>();
    if (!r.ok()) return "truncated in the connection info";
  }
  return nullptr;
}

const char* parse_model_defs(std::span<const std::uint8_t> packet, Version version,
                             ModelDefs& out) {
  std::span<const std::uint8_t> payload;
  if (const char* why = open_payload(packet, kMsgModelDef, payload)) return why;
  ByteReader r(payload);
  out = ModelDefs{};
  out.dataset_count = r.read<std::int32_t>();
  if (!plausible(out.dataset_count, 4, r)) return "bad dataset count";
  const bool sized = version.has_section_sizes();
  for (std::int32_t i = 0; i < out.dataset_count; ++i) {
    const auto type = r.read<std::int32_t>();
    std::size_t end = 0;
    if (sized) {
      const auto size = r.read<std::int32_t>();
      if (!r.ok() || size < 0 || static_cast<std::size_t>(size) > r.remaining()) {
        return "bad description size";
      }
      end = r.offset() + static_cast<std::size_t>(size);
    }
    if (!r.ok()) return "truncated in a description header";
    if (type == 0) {  // marker set
      std::string name;
      if (!r.read_cstring(&name)) return "bad marker set name";
      const auto markers = r.read<std::int32_t>();
      if (!plausible(markers, 1, r)) return "bad marker set size";
      for (std::int32_t m = 0; m < markers; ++m) {
        if (!r.read_cstring(nullptr)) return "bad marker name";
      }
      out.marker_sets.push_back(std::move(name));
    } else if (type == 1) {  // rigid body
      RigidBodyDef def;
      if (!r.read_cstring(&def.name)) return "bad rigid body name";
      def.id = r.read<std::int32_t>();
      def.parent_id = r.read<std::int32_t>();
      r.skip(12);  // pivot offset
      def.marker_count = r.read<std::int32_t>();
      if (!plausible(def.marker_count, 16, r)) return "bad rigid body marker count";
      r.skip(static_cast<std::size_t>(def.marker_count) * 16);  // positions and active labels
      if (version.major >= 4) {
        for (std::int32_t m = 0; m < def.marker_count; ++m) {
          if (!r.read_cstring(nullptr)) return "bad rigid body marker name";
        }
      }
      if (!r.ok()) return "truncated in a rigid body description";
      out.rigid_bodies.push_back(std::move(def));
    } else if (!sized) {
      // Before 4.1 nothing says how long an unknown description is: keep what was read.
      return nullptr;
    }
    if (sized && !r.seek(end)) return "description overruns its size";
  }
  return nullptr;
}

std::vector<std::uint8_t> connect_request(Version version) {
  std::vector<std::uint8_t> out;
  write_u16(out, kMsgConnect);
  write_u16(out, 256 + 4 + 4);
  const char name[] = "omni-estimator";
  out.insert(out.end(), name, name + sizeof(name) - 1);
  out.resize(4 + 256, 0);
  const std::uint8_t v[4] = {version.major, version.minor, 0, 0};
  out.insert(out.end(), v, v + 4);  // client application version
  out.insert(out.end(), v, v + 4);  // NatNet version requested
  return out;
}

std::vector<std::uint8_t> model_def_request() {
  std::vector<std::uint8_t> out;
  write_u16(out, kMsgRequestModelDef);
  write_u16(out, 0);
  return out;
}

std::vector<std::uint8_t> keep_alive() {
  std::vector<std::uint8_t> out;
  write_u16(out, kMsgKeepAlive);
  write_u16(out, 0);
  return out;
}

}  // namespace omni::estimator::natnet
