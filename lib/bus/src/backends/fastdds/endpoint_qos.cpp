#include "endpoint_qos.hpp"

#include <algorithm>

#include "duration.hpp"
#include "repair_times.hpp"

namespace omni::bus::fastdds {
namespace {

namespace dds = eprosima::fastdds::dds;

template <class EntityQos>
void apply_common(const Qos& qos, std::uint32_t depth, EntityQos& q) {
  q.reliability().kind = qos.reliability == Reliability::kReliable
                             ? dds::RELIABLE_RELIABILITY_QOS
                             : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = qos.durability == Durability::kTransientLocal
                            ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                            : dds::VOLATILE_DURABILITY_QOS;
  // Fast DDS turns data sharing on by itself for bounded types on one host. Its writer then
  // draws each sample from a shared pool the size of the history, which a reliable reader that
  // is slow or only half discovered holds on to: the writer refuses samples (seen as lockstep
  // stalls after take-off), and a killed process leaves its segment in /dev/shm. Everything
  // goes over loopback UDP instead, as on Cyclone.
  q.data_sharing().off();
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = static_cast<int32_t>(depth);
  // Fast DDS refuses a depth above its default 400 samples per instance.
  auto& limits = q.resource_limits();
  limits.max_samples_per_instance = std::max(limits.max_samples_per_instance, q.history().depth);
  limits.max_samples =
      std::max(limits.max_samples, limits.max_instances * limits.max_samples_per_instance);
  q.deadline().period = detail::to_duration(qos.deadline);
  q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = detail::to_duration(qos.liveliness_lease);
  if (qos.liveliness_lease.count() > 0) {
    q.liveliness().announcement_period = detail::to_duration(qos.liveliness_lease / 3);
  }
  detail::fastdds_repair::apply(q);
}

}  // namespace

dds::DataWriterQos writer_qos(const Qos& qos, dds::DataWriterQos base) {
  apply_common(qos, qos.depth, base);
  // Synchronous publication: the sample is on the wire when write() returns.
  base.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
  return base;
}

dds::DataReaderQos reader_qos(const Qos& qos, dds::DataReaderQos base) {
  apply_common(qos, qos.depth_for_reader(), base);
  return base;
}

}  // namespace omni::bus::fastdds
