#ifndef OMNI_BUS_FASTDDS_REPAIR_TIMES_HPP
#define OMNI_BUS_FASTDDS_REPAIR_TIMES_HPP

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <chrono>

// How a reliable Fast DDS stream notices and repairs a lost sample. Every endpoint of lib/bus
// takes these times, and so does the bare Fast DDS reference in bench/;
// tests/unit/bus/fastdds_repair_test.cpp drops datagrams against them.
namespace omni::bus::detail::fastdds_repair {

// Fast DDS heartbeats every 3 s by default: longer than a lockstep HAL waits for a step, so
// one lost mocap pose stalled the whole graph. The periodic heartbeat runs only while samples
// are unacknowledged, so an idle stream pays nothing for a short period.
inline constexpr std::chrono::milliseconds kHeartbeat{10};
// How long a reader waits to answer a heartbeat, and a writer a NACK.
inline constexpr std::chrono::microseconds kResponse{500};
// How long a writer ignores NACKs for a sample it has just sent. At Fast DDS's default of 0,
// every write arms a timer that fires at once, so each sample wakes the participant's event
// thread, which then takes the writer's lock: the closed-loop reliable hop costs half as much
// again (docs/PERFORMANCE.md, "NACK suppression"). Later writes do not re-arm an armed timer, so
// this costs one wake per period. A NACK that comes while its sample is suppressed is dropped,
// not deferred, so a repair can wait for the next heartbeat after the window: at most
// kNackSuppression + kHeartbeat after the send, well within a lockstep HAL's 200 ms per step.
inline constexpr std::chrono::milliseconds kNackSuppression{5};
static_assert(kNackSuppression < kHeartbeat,
              "a heartbeat must find the samples it announces NACK-able");

// The times, and a writer that heartbeats on its period only (repair_times.cpp says why).
void apply(eprosima::fastdds::dds::DataWriterQos& qos);
void apply(eprosima::fastdds::dds::DataReaderQos& qos);

}  // namespace omni::bus::detail::fastdds_repair

#endif  // OMNI_BUS_FASTDDS_REPAIR_TIMES_HPP
