#include "omni/estimator/natnet/natnet_decoder.hpp"

#include <stdexcept>

namespace omni::estimator::natnet {

NatNetDecoder::NatNetDecoder(DecoderConfig config)
    : config_(std::move(config)),
      version_(config_.version),
      clock_hz_(config_.clock_hz),
      selected_id_(config_.rigid_body_id) {
  if (config_.rigid_body_id < 0 && config_.rigid_body_name.empty()) {
    throw std::invalid_argument(
        "natnet.rigid_body_id / natnet.rigid_body_name (--natnet-rigid-body-id / "
        "--natnet-rigid-body-name): one must select the rigid body");
  }
  if (config_.version.major < 3) {
    throw std::invalid_argument("natnet.version: NatNet before 3.0 is not supported");
  }
}

std::optional<msg::MocapPose> NatNetDecoder::handle(std::span<const std::uint8_t> datagram,
                                                    std::uint64_t arrival_ns,
                                                    std::uint32_t clock_id, const char** why) {
  const char* reason = nullptr;
  const auto fail = [&](const char* r) {
    if (why != nullptr) *why = r;
    return std::nullopt;
  };
  const int id = message_id(datagram);
  if (id < 0) {
    ++counters_.malformed;
    return fail("shorter than its NatNet header says");
  }
  switch (id) {
    case kMsgServerInfo: {
      ServerInfo info;
      if ((reason = parse_server_info(datagram, info)) != nullptr) {
        ++counters_.malformed;
        return fail(reason);
      }
      if (info.natnet.major >= 3) version_ = info.natnet;
      if (config_.clock_hz == 0) clock_hz_ = info.clock_hz;
      server_ = std::move(info);
      return std::nullopt;
    }
    case kMsgModelDef: {
      ModelDefs defs;
      if ((reason = parse_model_defs(datagram, version_, defs)) != nullptr) {
        ++counters_.malformed;
        return fail(reason);
      }
      if (config_.rigid_body_id < 0) {
        for (const RigidBodyDef& def : defs.rigid_bodies) {
          if (def.name == config_.rigid_body_name) selected_id_ = def.id;
        }
      }
      return std::nullopt;
    }
    case kMsgFrameOfData:
      break;
    default:
      return std::nullopt;  // other traffic on the port (other clients' requests, pings)
  }
  ++counters_.frames;
  if ((reason = parse_frame(datagram, version_, frame_, selected_id_)) != nullptr) {
    ++counters_.malformed;
    return fail(reason);
  }
  const RigidBody* body = selected_id_ >= 0 ? frame_.find(selected_id_) : nullptr;
  if (body == nullptr) {
    ++counters_.body_absent;
    return fail("selected rigid body not in the frame");
  }
  const auto stamp =
      mid_exposure_stamp_ns(frame_, clock_hz_, arrival_ns, config_.network_transit_ns);
  if (!stamp) {
    ++counters_.unstamped;
    return fail("no clock rate yet (or bad frame stamps): cannot stamp at mid-exposure");
  }
  const NedPose ned = to_ned(*body, config_.conversion);
  msg::MocapPose pose{};
  pose.hdr.stamp_ns = *stamp;
  pose.hdr.origin_ns = *stamp;
  pose.hdr.seq = ++seq_;
  pose.hdr.clock_id = clock_id;
  for (int i = 0; i < 3; ++i) pose.position_ned_m[i] = ned.position_ned_m[i];
  pose.attitude_wxyz = {ned.attitude.w(), ned.attitude.x(), ned.attitude.y(), ned.attitude.z()};
  pose.tracking_valid = body->tracking_valid;
  pose.mean_error_m = body->mean_error_m;
  pose.rigid_body_id = body->id;
  pose.source = msg::MOCAP_SOURCE_NATNET;
  ++counters_.poses;
  return pose;
}

}  // namespace omni::estimator::natnet
