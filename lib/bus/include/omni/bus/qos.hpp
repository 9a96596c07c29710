#ifndef OMNI_BUS_QOS_HPP
#define OMNI_BUS_QOS_HPP

#include <chrono>
#include <cstdint>
#include <optional>
#include <string_view>

namespace omni::bus {

enum class Reliability : std::uint8_t { kBestEffort, kReliable };
enum class Durability : std::uint8_t { kVolatile, kTransientLocal };

// The subset of DDS QoS the project uses, in a form both backends map from.
// A zero deadline or lease means "none".
struct Qos {
  Reliability reliability = Reliability::kBestEffort;
  Durability durability = Durability::kVolatile;
  std::uint32_t depth = 1;  // keep-last, of the writer
  // A reader's keep-last; it merges the samples of every writer, so topics
  // with many writers (health) need more than one slot. 0 = same as depth.
  // History depth is not matched by DDS, so the two may differ.
  std::uint32_t reader_depth = 0;
  std::chrono::nanoseconds deadline{0};
  std::chrono::nanoseconds liveliness_lease{0};
  // What an ordinary reader asks for when it differs from the writer's offer; a node with
  // NodeOptions::late_joiner_history takes the writer's. Empty = the writer's.
  std::optional<Durability> reader_durability{};
  // The same for reliability: a best-effort reader matches a reliable writer, and is not
  // repaired by it.
  std::optional<Reliability> reader_reliability{};

  constexpr std::uint32_t depth_for_reader() const { return reader_depth ? reader_depth : depth; }
  // What an ordinary reader subscribes with: reader_durability and reader_reliability taken,
  // if any.
  constexpr Qos for_ordinary_reader() const {
    Qos q = *this;
    if (q.reader_durability) q.durability = *q.reader_durability;
    if (q.reader_reliability) q.reliability = *q.reader_reliability;
    q.reader_durability.reset();
    q.reader_reliability.reset();
    return q;
  }
  // What a recorder subscribes with: everything the writer offers.
  constexpr Qos for_recorder() const {
    Qos q = *this;
    q.reader_durability.reset();
    q.reader_reliability.reset();
    return q;
  }

  constexpr bool operator==(const Qos&) const = default;
};

// Chosen once per process at start-up (DESIGN.md §3): `realtime` keeps only
// the newest sample of a stream, `lockstep` drops nothing.
enum class QosProfile : std::uint8_t { kRealtime, kLockstep };

std::string_view to_string(QosProfile profile);
// Accepts "realtime" and "lockstep"; returns false on anything else.
bool parse_qos_profile(std::string_view text, QosProfile& out);

namespace qos {
// Sensor and pipeline streams in real time: only the newest value matters.
inline constexpr Qos kStream{Reliability::kBestEffort, Durability::kVolatile, 1, 0, {}, {}};
// Lockstep streams: reliable, and the writer keeps the last 256 samples. The pipeline has only
// one step in flight; a recorder outside the loop (omni-fly) is at most one of its run-until
// chunks (100 steps) behind, so 256 keeps all it has not acknowledged. The writer offers its
// history to late joiners (transient-local), and only a recorder takes it; the pipeline's
// readers stay volatile. Fast DDS 2.9 positions a volatile reader that matches mid-stream with
// a GAP over the writer's history, which the reader walks one sequence number at a time (two
// syscalls each), and the two can fall out of step so that the GAP comes at every heartbeat:
// omni-fly --attach's receive thread then spent minutes in that walk and missed its HAL's acks
// (docs/ARCHITECTURE.md, "Late joiners"). A transient-local reader is sent the samples instead.
inline constexpr Qos kLockstepStream{
    Reliability::kReliable, Durability::kTransientLocal, 256, 0, {}, {}, Durability::kVolatile};
// The four hops of a lockstep step (imu, vehicle_state, wrench_setpoint, actuator_command) and
// the allocator_status the controller pairs with the next one: written as kLockstepStream, read
// best effort by the pipeline. On Fast DDS 2.9 a reliable reader costs ~10 us more a hop, and a
// step is four hops in series. A sample lost to a stage is not repaired by DDS but by the HAL,
// which says an unanswered step again (docs/ARCHITECTURE.md, "A lockstep step is said again");
// a recorder still reads reliably.
inline constexpr Qos kLockstepChain = [] {
  Qos q = kLockstepStream;
  q.reader_reliability = Reliability::kBestEffort;
  return q;
}();
// Operator commands and their acks.
inline constexpr Qos kCommand{Reliability::kReliable, Durability::kVolatile, 16, 64, {}, {}};
// State a late joiner needs at once (health, hal_status).
inline constexpr Qos kLatched{Reliability::kReliable, Durability::kTransientLocal, 1, 128, {}, {}};
}  // namespace qos

}  // namespace omni::bus

#endif  // OMNI_BUS_QOS_HPP
