#include "repair_times.hpp"

#include "duration.hpp"

namespace omni::bus::detail::fastdds_repair {

void apply(eprosima::fastdds::dds::DataWriterQos& qos) {
  auto& times = qos.reliable_writer_qos().times;
  times.heartbeatPeriod = to_duration(kHeartbeat);
  times.nackResponseDelay = to_duration(kResponse);
  times.nackSupressionDuration = to_duration(kNackSuppression);
}

void apply(eprosima::fastdds::dds::DataReaderQos& qos) {
  qos.reliable_reader_qos().times.heartbeatResponseDelay = to_duration(kResponse);
}

}  // namespace omni::bus::detail::fastdds_repair
