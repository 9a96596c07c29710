// A lockstep stream with the QoS lib/bus's Fast DDS backend gives it, repair times included
// (heartbeat, responses, NACK suppression), over Fast DDS's own test transport, which here
// drops the first transmission of every tenth sample and, of every thirtieth, the first repair
// too. Nothing may be lost, and losses must be repaired well within the 200 ms a lockstep HAL
// waits for a step (DESIGN.md §5). Were the suppression longer than the history lasts, a stream
// would lose what falls out of it before the repair; were it to outlast the heartbeat, a stalled
// step would wait for it.
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "domain_lease.hpp"
#include "endpoint_qos.hpp"
#include "imu_wire.hpp"
#include "omni/bus/qos.hpp"
#include "repair_times.hpp"
#include "wait.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using Wire = omni_fastdds::msg::Imu;
using namespace std::chrono_literals;

// The stream under test, mapped to Fast DDS by lib/bus's own endpoint QoS, as the backend maps it.
constexpr omni::bus::Qos kStream = omni::bus::qos::kLockstepStream;
// What a lockstep writer can still resend.
constexpr int kHistory = static_cast<int>(kStream.depth);
constexpr std::uint64_t kDropEvery = 10;
constexpr std::uint64_t kDropRepairEvery = 30;
// The longest a repair may take with these times (a NACK suppressed, then the next heartbeat,
// its answer and the resend; twice where the repair is lost too), with room for this machine's
// scheduling. Most repairs must come within it; a stalled step must come within the HAL's 200 ms.
constexpr auto kRepairBound = 2 * (omni::bus::detail::fastdds_repair::kNackSuppression +
                                   omni::bus::detail::fastdds_repair::kHeartbeat) +
                              40ms;
constexpr auto kLate = 5ms;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

struct Received {
  std::uint64_t seq;
  std::int64_t latency_ns;
};

class Collector : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    Wire sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex_);
      received_.push_back(
          {sample.hdr().seq(), now_ns() - static_cast<std::int64_t>(sample.hdr().stamp_ns())});
      changed_.notify_all();
    }
  }

  // Waits until `count` samples have arrived, or `timeout` has passed.
  bool wait_for(std::size_t count, Clock::duration timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return received_.size() >= count; });
  }

  std::vector<Received> received() {
    std::lock_guard lock(mutex_);
    return received_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Received> received_;
};

// The test transport calls this for each DATA submessage, positioned on its body: extra flags
// and octets-to-inline-QoS (4), reader id (4), writer id (4), then the sequence number.
class Dropper {
 public:
  bool operator()(eprosima::fastrtps::rtps::CDRMessage_t& msg) {
    const std::uint8_t* body = msg.buffer + msg.pos;
    if ((body[11] & 0xc0) != 0) return false;  // a built-in writer's: discovery, liveliness
    const bool little = msg.msg_endian == eprosima::fastrtps::rtps::LITTLEEND;
    std::uint64_t seq = 0;
    for (int i = 0; i < 4; ++i) {  // the low word: these runs stay far below 2^32 samples
      const std::uint8_t byte = body[16 + (little ? 3 - i : i)];
      seq = seq << 8 | byte;
    }
    if (seq % kDropEvery != 0) return false;
    const int sent = (*transmissions_)[seq]++;
    return sent == 0 || (sent == 1 && seq % kDropRepairEvery == 0);
  }

 private:
  // Shared, because the transport keeps copies of its descriptor's filter.
  std::shared_ptr<std::map<std::uint64_t, int>> transmissions_ =
      std::make_shared<std::map<std::uint64_t, int>>();
};

// A participant of the host profile (deploy/dds/fastdds-host.xml, loaded by SetUpTestSuite);
// a lossy one sends through the test transport instead, set as the profile's own is.
fdds::DomainParticipant* participant(int domain, bool lossy) {
  namespace rtps = eprosima::fastdds::rtps;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile("omni_host", qos) != ReturnCode_t::RETCODE_OK)
    return nullptr;
  if (lossy) {
    auto& transports = qos.transport().user_transports;
    const auto* profile =
        transports.size() == 1
            ? dynamic_cast<const rtps::SocketTransportDescriptor*>(transports.front().get())
            : nullptr;
    if (profile == nullptr) return nullptr;
    auto transport = std::make_shared<rtps::test_UDPv4TransportDescriptor>();
    static_cast<rtps::SocketTransportDescriptor&>(*transport) = *profile;
    transport->drop_data_messages_filter_ = Dropper{};
    transports = {transport};
  }
  return factory->create_participant(domain, qos);
}

// One lockstep stream: a reliable, transient-local writer keeping kHistory samples, and a
// volatile reliable reader, as lib/bus's backend makes them, in participants of their own.
class LossyStream : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Both ends live in this process; without this Fast DDS hands samples across in memory and
    // no datagram is sent, let alone dropped. The graph's services are processes of their own.
    eprosima::fastrtps::LibrarySettingsAttributes library;
    library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
    fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(OMNI_FASTDDS_PROFILE);
  }

  void SetUp() override {
    const int domain = omni::test::test_domain();
    sender_ = participant(domain, true);
    receiver_ = participant(domain, false);
    ASSERT_NE(sender_, nullptr);
    ASSERT_NE(receiver_, nullptr);
    for (auto* p : {sender_, receiver_}) {
      fdds::TypeSupport type(new omni_fastdds::msg::ImuPubSubType());
      ASSERT_EQ(type.register_type(p, "omni::msg::Imu"), ReturnCode_t::RETCODE_OK);
    }
    auto* wtopic = sender_->create_topic("repair", "omni::msg::Imu", fdds::TOPIC_QOS_DEFAULT);
    auto* rtopic = receiver_->create_topic("repair", "omni::msg::Imu", fdds::TOPIC_QOS_DEFAULT);
    auto* pub = sender_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    auto* sub = receiver_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);

    const fdds::DataWriterQos wq =
        omni::bus::fastdds::writer_qos(kStream, pub->get_default_datawriter_qos());
    const fdds::DataReaderQos rq = omni::bus::fastdds::reader_qos(
        kStream.for_ordinary_reader(), sub->get_default_datareader_qos());

    writer_ = pub->create_datawriter(wtopic, wq);
    reader_ = sub->create_datareader(rtopic, rq, &collector_);
    ASSERT_NE(writer_, nullptr);
    ASSERT_NE(reader_, nullptr);
    fdds::PublicationMatchedStatus wstatus;
    fdds::SubscriptionMatchedStatus rstatus;
    omni::test::wait_until(
        [&] {
          writer_->get_publication_matched_status(wstatus);
          reader_->get_subscription_matched_status(rstatus);
          return wstatus.current_count == 1 && rstatus.current_count == 1;
        },
        10s);
    ASSERT_EQ(wstatus.current_count, 1) << "the writer never matched the reader";
    ASSERT_EQ(rstatus.current_count, 1) << "the reader never matched the writer";
  }

  void TearDown() override {
    for (auto* p : {sender_, receiver_}) {
      if (p == nullptr) continue;
      p->delete_contained_entities();
      fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
    }
  }

  bool write(std::uint32_t seq) {
    sample_.hdr().seq(seq);
    sample_.hdr().stamp_ns(static_cast<std::uint64_t>(now_ns()));
    return writer_->write(&sample_);
  }

  // Every sample once and in order; the samples that waited for a repair (the dropped ones and
  // those held behind them) as many as the drops make, and nine in ten of them within the bound.
  void expect_all_repaired(const std::vector<Received>& got, std::uint32_t count,
                           std::size_t min_late) {
    ASSERT_EQ(got.size(), count);
    std::vector<std::int64_t> late;
    for (std::uint32_t i = 0; i < count; ++i) {
      ASSERT_EQ(got[i].seq, i + 1) << "sample " << i + 1 << " lost or out of order";
      if (got[i].latency_ns > std::chrono::nanoseconds(kLate).count())
        late.push_back(got[i].latency_ns);
    }
    ASSERT_GE(late.size(), min_late) << "too few samples waited for a repair: were any dropped?";
    std::sort(late.begin(), late.end());
    const std::int64_t p90 = late[late.size() * 9 / 10];
    std::printf("%zu of %u samples waited over 5 ms for a repair: 90 %% within %.1f ms, all %.1f\n",
                late.size(), count, static_cast<double>(p90) / 1e6,
                static_cast<double>(late.back()) / 1e6);
    EXPECT_LT(p90, std::chrono::nanoseconds(kRepairBound).count())
        << "repairs are slower than the repair times allow";
  }

  fdds::DomainParticipant* sender_ = nullptr;
  fdds::DomainParticipant* receiver_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  Collector collector_;
  Wire sample_;
};

// The lockstep case: nothing more is written until the sample arrives, so only the periodic
// heartbeat can reveal a loss.
TEST_F(LossyStream, AStalledStepIsRepairedWellWithinTheLockstepTimeout) {
  constexpr std::uint32_t kSteps = 200;
  for (std::uint32_t seq = 1; seq <= kSteps; ++seq) {
    ASSERT_TRUE(write(seq));
    ASSERT_TRUE(collector_.wait_for(seq, 200ms)) << "step " << seq << " missed the HAL's timeout";
  }
  // Of the 20 drops, a heartbeat can come soon enough after one to repair it within 5 ms.
  expect_all_repaired(collector_.received(), kSteps, kSteps / kDropEvery / 2);
}

// A recorder's case: the stream goes on while one of its samples is lost, five writes in each
// suppression window finding its timer armed. At 1 kHz the history reaches back 256 ms.
TEST_F(LossyStream, AStreamLosesNothingWhileItKeepsFlowing) {
  constexpr std::uint32_t kSamples = 1000;
  auto next = Clock::now();
  for (std::uint32_t seq = 1; seq <= kSamples; ++seq) {
    ASSERT_TRUE(write(seq));
    next += 1ms;
    std::this_thread::sleep_until(next);
  }
  ASSERT_TRUE(collector_.wait_for(kSamples, 5s))
      << "only " << collector_.received().size() << " of " << kSamples << " arrived";
  expect_all_repaired(collector_.received(), kSamples, kSamples / kDropEvery);
}

}  // namespace
