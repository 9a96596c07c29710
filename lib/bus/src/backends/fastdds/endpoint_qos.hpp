#ifndef OMNI_BUS_FASTDDS_ENDPOINT_QOS_HPP
#define OMNI_BUS_FASTDDS_ENDPOINT_QOS_HPP

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "omni/bus/qos.hpp"

// lib/bus's Qos in Fast DDS's terms: what the backend gives each writer and reader, what the
// bare Fast DDS reference in bench/ measures, and what the repair test drops datagrams against,
// so the three cannot drift apart. `base` is the entity's default QoS, which carries the XML
// profile; a reader's Qos is the one Node::reader_qos has resolved.
namespace omni::bus::fastdds {

eprosima::fastdds::dds::DataWriterQos writer_qos(const Qos& qos,
                                                 eprosima::fastdds::dds::DataWriterQos base);
eprosima::fastdds::dds::DataReaderQos reader_qos(const Qos& qos,
                                                 eprosima::fastdds::dds::DataReaderQos base);

}  // namespace omni::bus::fastdds

#endif  // OMNI_BUS_FASTDDS_ENDPOINT_QOS_HPP
