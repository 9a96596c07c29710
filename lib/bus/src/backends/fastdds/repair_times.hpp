#ifndef OMNI_BUS_FASTDDS_REPAIR_TIMES_HPP
#define OMNI_BUS_FASTDDS_REPAIR_TIMES_HPP

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <chrono>

// How a reliable Fast DDS stream notices and repairs a lost sample. Every endpoint of lib/bus
// takes these times; tests/unit/bus/fastdds_repair_test.cpp drops datagrams against them.
namespace omni::bus::detail::fastdds_repair {

// Fast DDS heartbeats every 3 s by default: longer than a lockstep HAL waits for a step, so
// one lost mocap pose stalled the whole graph. The periodic heartbeat only runs while samples
// are unacknowledged, so a short period costs nothing in steady state.
inline constexpr std::chrono::milliseconds kHeartbeat{10};
// How long a reader waits to answer a heartbeat, and a writer a NACK.
inline constexpr std::chrono::microseconds kResponse{500};
// How long a writer ignores a NACK for a sample it has just sent. At Fast DDS's default of 0
// every write re-arms a timer that fires at once, which wakes the participant's event thread
// and takes the writer's lock once per sample: three context switches a sample instead of one,
// and a closed-loop reliable hop of ~42 µs one way instead of ~27 µs on this machine
// (docs/PERFORMANCE.md). An armed timer is not re-armed by later writes, so 5 ms costs one wake
// per 5 ms and delays a repair by at most that, which is less than the heartbeat period a
// stalled lockstep graph waits for anyway.
inline constexpr std::chrono::milliseconds kNackSuppression{5};

void apply(eprosima::fastdds::dds::DataWriterQos& qos);
void apply(eprosima::fastdds::dds::DataReaderQos& qos);

}  // namespace omni::bus::detail::fastdds_repair

#endif  // OMNI_BUS_FASTDDS_REPAIR_TIMES_HPP
