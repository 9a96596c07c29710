#ifndef OMNI_ESTIMATOR_NATNET_NATNET_DECODER_HPP
#define OMNI_ESTIMATOR_NATNET_NATNET_DECODER_HPP

// Turns the datagrams of a Motive data stream into the estimator's mocap_pose, without sockets:
// learns the NatNet version and clock rate from server info, resolves a rigid body name from
// the model definitions, selects that body in each frame, converts it to NED and stamps it at
// its camera mid-exposure time on the receiver's clock.
//
// A frame arriving before the clock rate is known (no server info yet, none configured) cannot
// be stamped and is dropped, counted as unstamped: fusing it at its arrival time would bias the
// estimate by the whole system latency.

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "omni/estimator/natnet/motive_frame.hpp"
#include "omni/estimator/natnet/natnet_packets.hpp"
#include "omni/msg/mocap_pose.hpp"

namespace omni::estimator::natnet {

struct DecoderConfig {
  std::int32_t rigid_body_id = -1;  // >= 0 selects by id; else by name
  std::string rigid_body_name;
  FrameConversion conversion;
  std::uint64_t clock_hz = 0;  // 0: from the server info
  Version version{3, 0};       // until the server info says otherwise
  std::uint64_t network_transit_ns = 0;
};

struct DecoderCounters {
  std::uint64_t frames = 0;
  std::uint64_t malformed = 0;
  std::uint64_t body_absent = 0;  // the selected body is not in the frame (or not resolved)
  std::uint64_t unstamped = 0;
  std::uint64_t poses = 0;
};

class NatNetDecoder {
 public:
  explicit NatNetDecoder(DecoderConfig config);  // throws std::invalid_argument

  // Handles one datagram received at arrival_ns (CLOCK_MONOTONIC); a pose when it was a frame
  // holding the selected body. `clock_id` goes into the pose's header. `why` gets a static
  // reason when a datagram was refused.
  std::optional<msg::MocapPose> handle(std::span<const std::uint8_t> datagram,
                                       std::uint64_t arrival_ns, std::uint32_t clock_id,
                                       const char** why = nullptr);

  const DecoderCounters& counters() const { return counters_; }
  std::int32_t selected_id() const { return selected_id_; }
  std::uint64_t clock_hz() const { return clock_hz_; }
  // The clock rate and the selected body are both known: nothing is left to ask Motive for.
  bool satisfied() const { return clock_hz_ != 0 && selected_id_ >= 0; }
  Version version() const { return version_; }
  const std::optional<ServerInfo>& server() const { return server_; }

 private:
  DecoderConfig config_;
  Version version_;
  std::uint64_t clock_hz_;
  std::int32_t selected_id_;
  std::optional<ServerInfo> server_;
  Frame frame_;
  std::uint64_t seq_ = 0;
  DecoderCounters counters_;
};

}  // namespace omni::estimator::natnet

#endif  // OMNI_ESTIMATOR_NATNET_NATNET_DECODER_HPP
