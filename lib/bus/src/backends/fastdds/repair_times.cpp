#include "repair_times.hpp"

#include "duration.hpp"

namespace omni::bus::detail::fastdds_repair {

void apply(eprosima::fastdds::dds::DataWriterQos& qos) {
  auto& times = qos.reliable_writer_qos().times;
  times.heartbeatPeriod = to_duration(kHeartbeat);
  times.nackResponseDelay = to_duration(kResponse);
  times.nackSupressionDuration = to_duration(kNackSuppression);
  // A writer whose keep-last history is full (any lockstep stream after its first 256 samples)
  // sends a heartbeat with every sample, and every reader answers each one with an ACKNACK:
  // two more wake-ups a sample, off the hop's path but on the graph's two cores
  // (docs/PERFORMANCE.md, "Heartbeat piggyback"). The periodic heartbeat alone still finds a
  // loss within the bound of repair_times.hpp, kNackSuppression + kHeartbeat.
  qos.reliable_writer_qos().disable_heartbeat_piggyback = true;
}

void apply(eprosima::fastdds::dds::DataReaderQos& qos) {
  qos.reliable_reader_qos().times.heartbeatResponseDelay = to_duration(kResponse);
}

}  // namespace omni::bus::detail::fastdds_repair
