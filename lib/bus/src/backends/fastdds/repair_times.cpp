#include "repair_times.hpp"

namespace omni::bus::detail::fastdds_repair {
namespace {

eprosima::fastrtps::Duration_t duration(std::chrono::nanoseconds ns) {
  return {static_cast<int32_t>(ns.count() / 1'000'000'000),
          static_cast<uint32_t>(ns.count() % 1'000'000'000)};
}

}  // namespace

void apply(eprosima::fastdds::dds::DataWriterQos& qos) {
  auto& times = qos.reliable_writer_qos().times;
  times.heartbeatPeriod = duration(kHeartbeat);
  times.nackResponseDelay = duration(kResponse);
  times.nackSupressionDuration = duration(kNackSuppression);
}

void apply(eprosima::fastdds::dds::DataReaderQos& qos) {
  qos.reliable_reader_qos().times.heartbeatResponseDelay = duration(kResponse);
}

}  // namespace omni::bus::detail::fastdds_repair
