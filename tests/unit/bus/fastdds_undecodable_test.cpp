// A sample whose bytes will not decode, from a writer that is not lib/bus (a foreign tool, a
// fuzzer, a C program whose bool was never set): Fast CDR throws for a boolean byte that is
// neither 0 nor 1, and fastddsgen's type support does not catch it. Out of Fast DDS's receive
// thread that ended the process. The node must drop the sample, count it, and go on.
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstring>
#include <thread>
#include <vector>

#include "domain_lease.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "wait.hpp"

#pragma push_macro("omni")
#define omni omni_fastdds
#include "omni/msg/mocap_pose.h"
#include "omni/msg/mocap_posePubSubTypes.h"
#pragma pop_macro("omni")

namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using namespace std::chrono_literals;
using Bytes = std::vector<unsigned char>;

// Sends whatever bytes it is given as the serialised sample, under MocapPose's type name.
class RawType : public fdds::TopicDataType {
 public:
  RawType() {
    setName("omni::msg::MocapPose");
    m_typeSize = 1024;
    m_isGetKeyDefined = false;
    auto_fill_type_object(false);
    auto_fill_type_information(false);
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const Bytes& b = *static_cast<Bytes*>(data);
    std::memcpy(payload->data, b.data(), b.size());
    payload->length = static_cast<uint32_t>(b.size());
    payload->encapsulation = b[1] == 1 ? CDR_LE : CDR_BE;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto n = static_cast<uint32_t>(static_cast<Bytes*>(data)->size());
    return [n] { return n; };
  }
  void* createData() override { return new Bytes(); }
  void deleteData(void* data) override { delete static_cast<Bytes*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

Bytes serialised(bool tracking_valid, std::uint64_t seq) {
  omni_fastdds::msg::MocapPose pose;
  pose.hdr().seq(seq);
  pose.hdr().stamp_ns(seq * 1000);
  pose.attitude_wxyz()[0] = 1.0;
  pose.tracking_valid(tracking_valid);
  omni_fastdds::msg::MocapPosePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&pose, &payload));
  return Bytes(payload.data, payload.data + payload.length);
}

// The one byte in which tracking_valid false and true differ is the boolean; 2 is neither.
Bytes spoiled(std::uint64_t seq) {
  Bytes bad = serialised(false, seq);
  const Bytes good = serialised(true, seq);
  int differing = 0;
  for (std::size_t i = 0; i < bad.size(); ++i) {
    if (bad[i] != good[i]) {
      bad[i] = 2;
      ++differing;
    }
  }
  EXPECT_EQ(differing, 1);
  return bad;
}

// A writer that is not lib/bus, on the host profile the node has loaded, under MocapPose's name.
class ForeignWriter {
 public:
  ForeignWriter(int domain, bool keep_all) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos pqos;
    if (factory->get_participant_qos_from_profile("omni_host", pqos) != ReturnCode_t::RETCODE_OK)
      return;
    participant_ = factory->create_participant(domain, pqos);
    if (participant_ == nullptr || type_.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      return;
    fdds::Topic* topic =
        participant_->create_topic("mocap_pose", type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::Publisher* publisher = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    fdds::DataWriterQos wqos = publisher->get_default_datawriter_qos();
    wqos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    wqos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    if (keep_all) wqos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    writer_ = publisher->create_datawriter(topic, wqos);
  }
  ~ForeignWriter() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  ForeignWriter(const ForeignWriter&) = delete;
  ForeignWriter& operator=(const ForeignWriter&) = delete;

  bool ready() const { return writer_ != nullptr; }
  bool matched() const {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count == 1;
  }
  bool write(Bytes bytes) { return writer_->write(&bytes); }

 private:
  fdds::TypeSupport type_{new RawType()};
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
};

TEST(FastDdsUndecodable, ASampleThatWillNotDecodeIsDroppedAndCountedAndTheNextOneArrives) {
  omni::bus::NodeOptions o;
  o.backend = omni::bus::Backend::kFastDds;
  o.domain = omni::test::test_domain();
  omni::bus::Node node("victim", o);
  std::vector<omni::msg::MocapPose> got;
  auto sub = node.subscribe(omni::bus::topics::mocap_pose,
                            [&](const omni::msg::MocapPose& p) { got.push_back(p); });

  ForeignWriter writer(o.domain, false);
  ASSERT_TRUE(writer.ready());
  ASSERT_TRUE(
      omni::test::spin_until([&] { return sub.matched() == 1 && writer.matched(); }, 10s, node));
  const Bytes bad = spoiled(1);
  {
    // The premise: the generated type support lets Fast CDR's exception out.
    omni_fastdds::msg::MocapPosePubSubType generated;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bad.size()));
    std::memcpy(payload.data, bad.data(), bad.size());
    payload.length = static_cast<uint32_t>(bad.size());
    omni_fastdds::msg::MocapPose decoded;
    EXPECT_ANY_THROW(generated.deserialize(&payload, &decoded));
  }
  // One at a time: the stream keeps only its newest sample for a reader.
  Bytes first = serialised(true, 1);
  ASSERT_TRUE(writer.write(first));
  ASSERT_TRUE(omni::test::spin_until([&] { return !got.empty(); }, 10s, node));
  got.clear();
  ASSERT_TRUE(writer.write(bad));
  ASSERT_TRUE(omni::test::spin_until([&] { return node.events().undecodable == 1; }, 10s, node));
  EXPECT_TRUE(got.empty()) << "the bad sample is not handed over, half decoded or not";
  Bytes next = serialised(true, 2);
  ASSERT_TRUE(writer.write(next));
  ASSERT_TRUE(omni::test::spin_until([&] { return !got.empty(); }, 10s, node));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].hdr.seq, 2u);
  EXPECT_TRUE(got[0].tracking_valid);
  EXPECT_EQ(node.events().undecodable, 1u);
}

// Queued behind one that will not decode, a good sample is still handed over: Fast DDS's take
// drops the bad one and returns the next in the same call.
TEST(FastDdsUndecodable, TheGoodSamplesQueuedBehindABadOneAllArrive) {
  omni::bus::NodeOptions o;
  o.backend = omni::bus::Backend::kFastDds;
  o.domain = omni::test::test_domain();
  o.profile = omni::bus::QosProfile::kLockstep;  // the reader keeps what is queued
  omni::bus::Node node("victim", o);
  std::vector<std::uint64_t> got;
  auto sub = node.subscribe(omni::bus::topics::mocap_pose,
                            [&](const omni::msg::MocapPose& p) { got.push_back(p.hdr.seq); });
  ForeignWriter writer(o.domain, true);
  ASSERT_TRUE(writer.ready());
  ASSERT_TRUE(
      omni::test::spin_until([&] { return sub.matched() == 1 && writer.matched(); }, 10s, node));
  // Written while the node does not spin, so that they queue in its reader.
  std::vector<Bytes> samples{spoiled(1), serialised(true, 2), spoiled(3), spoiled(4),
                             serialised(true, 5)};
  for (const Bytes& b : samples) ASSERT_TRUE(writer.write(b));
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(omni::test::spin_until([&] { return got.size() >= 2; }, 10s, node));
  omni::test::spin_for(200ms, node);
  EXPECT_EQ(got, (std::vector<std::uint64_t>{2, 5}));
  EXPECT_EQ(node.events().undecodable, 3u);
}

}  // namespace
