// Reliable streams with lib/bus's repair times (heartbeat, responses, NACK suppression), over
// Fast DDS's own test transport dropping every tenth DATA datagram the writer sends. Nothing
// may be lost, and every loss must be repaired well within the 200 ms a lockstep HAL waits for
// a step (DESIGN.md §5). The suppression is what these guard: set it past the heartbeat's reach
// and a stalled step waits that long, set it so that writes keep postponing it and a stream
// loses what falls out of the writer's history before the repair.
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

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "domain_lease.hpp"
#include "repair_times.hpp"

#pragma push_macro("omni")
#define omni omni_fastdds
#include "omni/msg/imu.h"
#include "omni/msg/imuPubSubTypes.h"
#pragma pop_macro("omni")

namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using Wire = omni_fastdds::msg::Imu;
using namespace std::chrono_literals;

// The lockstep streams' history (lib/bus qos::kLockstepStream): what a writer can still resend.
constexpr int kHistory = 256;
constexpr int kDropPercent = 10;
// What a lockstep HAL waits for a step, less a margin for this machine's scheduling stalls.
constexpr auto kRepairLimit = 150ms;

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

fdds::DomainParticipant* participant(int domain, bool lossy) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  factory->load_XML_profiles_file(OMNI_FASTDDS_PROFILE);
  // Both ends live in this process; without this Fast DDS hands samples across in memory and no
  // datagram is ever sent, let alone dropped. The graph's services are processes of their own.
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  fdds::DomainParticipantQos qos;
  factory->get_participant_qos_from_profile("omni_host", qos);
  if (lossy) {
    // The host profile's loopback transport, with the writer's DATA datagrams thinned.
    auto transport = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
    transport->interfaceWhiteList = {"127.0.0.1"};
    transport->maxInitialPeersRange = 120;
    transport->dropDataMessagesPercentage = kDropPercent;
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports = {transport};
  }
  return factory->create_participant(domain, qos);
}

// One lockstep stream: a reliable, transient-local writer keeping kHistory samples, and a
// volatile reliable reader, both with lib/bus's repair times, in participants of their own.
class LossyStream : public ::testing::Test {
 protected:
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

    fdds::DataWriterQos wq = pub->get_default_datawriter_qos();
    wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    wq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = kHistory;
    wq.data_sharing().off();
    wq.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
    omni::bus::detail::fastdds_repair::apply(wq);
    fdds::DataReaderQos rq = sub->get_default_datareader_qos();
    rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = kHistory;
    rq.data_sharing().off();
    omni::bus::detail::fastdds_repair::apply(rq);

    writer_ = pub->create_datawriter(wtopic, wq);
    reader_ = sub->create_datareader(rtopic, rq, &collector_);
    ASSERT_NE(writer_, nullptr);
    ASSERT_NE(reader_, nullptr);
    const auto deadline = Clock::now() + 10s;
    fdds::PublicationMatchedStatus wstatus;
    fdds::SubscriptionMatchedStatus rstatus;
    while (Clock::now() < deadline) {
      writer_->get_publication_matched_status(wstatus);
      reader_->get_subscription_matched_status(rstatus);
      if (wstatus.current_count == 1 && rstatus.current_count == 1) break;
      std::this_thread::sleep_for(10ms);
    }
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

  void write(std::uint32_t seq) {
    sample_.hdr().seq(seq);
    sample_.hdr().stamp_ns(static_cast<std::uint64_t>(now_ns()));
    ASSERT_TRUE(writer_->write(&sample_));
  }

  // Every sample once, in order, none later than the limit; and enough of them late that the
  // drops happened and were repaired rather than never made.
  void expect_all_repaired(const std::vector<Received>& got, std::uint32_t count) {
    ASSERT_EQ(got.size(), count);
    std::int64_t worst = 0;
    int late = 0;
    for (std::uint32_t i = 0; i < count; ++i) {
      ASSERT_EQ(got[i].seq, i + 1) << "sample " << i + 1 << " lost or out of order";
      worst = std::max(worst, got[i].latency_ns);
      if (got[i].latency_ns > std::chrono::nanoseconds(5ms).count()) ++late;
    }
    std::printf("%d of %u samples waited over 5 ms for a repair; the slowest %.1f ms\n", late,
                count, static_cast<double>(worst) / 1e6);
    EXPECT_LT(worst, std::chrono::nanoseconds(kRepairLimit).count())
        << "the slowest repair took " << worst / 1'000'000 << " ms";
    EXPECT_GE(late, static_cast<int>(count) * kDropPercent / 100 / 2)
        << "too few samples waited for a repair: were any dropped?";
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
    write(seq);
    ASSERT_TRUE(collector_.wait_for(seq, 1s)) << "step " << seq << " never arrived";
  }
  expect_all_repaired(collector_.received(), kSteps);
}

// A recorder's case: the stream goes on while one of its samples is lost, every write finding
// the suppression timer already armed. 2 kHz keeps the history 128 ms deep.
TEST_F(LossyStream, AStreamLosesNothingWhileItKeepsFlowing) {
  constexpr std::uint32_t kSamples = 1000;
  auto next = Clock::now();
  for (std::uint32_t seq = 1; seq <= kSamples; ++seq) {
    write(seq);
    next += 500us;
    std::this_thread::sleep_until(next);
  }
  ASSERT_TRUE(collector_.wait_for(kSamples, 5s))
      << "only " << collector_.received().size() << " of " << kSamples << " arrived";
  expect_all_repaired(collector_.received(), kSamples);
}

}  // namespace
