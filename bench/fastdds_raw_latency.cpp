// The raw Fast DDS reference for the bus benchmark: the same type, profile,
// QoS and rate, but no lib/bus. The pong echoes from inside the listener and
// the ping times echoes there too, so nothing waits for another thread.
//
// --closed-loop sends each ping as the previous echo arrives, as ddsperf's ping does without a
// rate: that is the floor of a lockstep hop, where nobody waits for a timer. --reliable gives
// both sides a lockstep stream's QoS, with Fast DDS's own acknowledgement traffic and lib/bus's
// repair times (heartbeat, responses, NACK suppression). --lockstep gives them the QoS of a
// lockstep step's hops, as the pipeline reads them: a reliable writer read best effort
// (bus::qos::kLockstepChain).
#include <time.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

#include "endpoint_qos.hpp"
#include "imu_wire.hpp"
#include "latency_summary.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
using Wire = omni_fastdds::msg::Imu;

std::uint64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ull +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

struct Listener : fdds::DataReaderListener {
  fdds::DataWriter* echo = nullptr;  // pong: write back what arrives
  std::mutex mutex;
  std::vector<std::uint64_t> rtt;  // ping: time what arrives
  std::atomic<bool> measuring{false};
  // Closed loop: each echo sends the next ping, until `running` falls.
  fdds::DataWriter* next_ping = nullptr;
  std::atomic<bool> running{false};
  std::atomic<std::uint64_t> sent{0};
  std::atomic<std::uint64_t> echoes{0};
  Wire sample;
  Wire ping;

  std::mutex ping_mutex;  // the loop's echoes and its stall restart both send

  bool answers_last_ping(const Wire& echo) {
    std::lock_guard lock(ping_mutex);
    return echo.hdr().seq() == ping.hdr().seq();
  }

  void send_ping() {
    std::lock_guard lock(ping_mutex);
    ping.hdr().seq(ping.hdr().seq() + 1);
    ping.hdr().stamp_ns(now_ns());
    next_ping->write(&ping);
    if (measuring) ++sent;
  }

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (echo != nullptr) {
        echo->write(&sample);
      } else {
        if (measuring) {
          std::lock_guard lock(mutex);
          rtt.push_back(now_ns() - sample.hdr().stamp_ns());
        }
        ++echoes;
        if (running && answers_last_ping(sample)) send_ping();
      }
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Raw Fast DDS round-trip latency (reference for omni-bench-bus)",
               "omni-bench-fastdds-raw");
  std::string mode;
  int domain = 0;
  double rate = 1000.0, seconds = 10.0, warmup = 1.0;
  app.add_option("mode", mode, "ping or pong")->required()->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--domain", domain, "DDS domain")->check(CLI::Range(0, 232));
  app.add_option("--rate", rate, "Pings per second")->check(CLI::PositiveNumber);
  app.add_option("--seconds", seconds, "Measured duration")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "Unmeasured lead-in, s")->check(CLI::NonNegativeNumber);
  bool closed_loop = false, reliable = false, lockstep = false;
  app.add_flag("--closed-loop", closed_loop,
               "Send each ping when the last echo arrives (no rate), like ddsperf ping");
  app.add_flag("--reliable", reliable, "Reliable instead of best-effort, on both sides");
  app.add_flag("--lockstep", lockstep,
               "A lockstep step's hop: reliable writers, read best effort by the pipeline")
      ->excludes("--reliable");
  CLI11_PARSE(app, argc, argv);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  factory->load_XML_profiles_file(OMNI_FASTDDS_PROFILE);
  fdds::DomainParticipantQos pqos;
  factory->get_participant_qos_from_profile("omni_host", pqos);
  auto* participant = factory->create_participant(domain, pqos);
  if (participant == nullptr) return 2;
  fdds::TypeSupport type(new omni_fastdds::msg::ImuPubSubType());
  type.register_type(participant, "omni::msg::Imu");
  auto* ping_topic =
      participant->create_topic("bench_ping", "omni::msg::Imu", fdds::TOPIC_QOS_DEFAULT);
  auto* pong_topic =
      participant->create_topic("bench_pong", "omni::msg::Imu", fdds::TOPIC_QOS_DEFAULT);
  auto* pub = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  auto* sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  // The graph's own wire: lib/bus's mapping of a real-time stream, or of a lockstep one, whose
  // readers are ordinary ones (volatile; best effort on a step's hops).
  const omni::bus::Qos stream = lockstep   ? omni::bus::qos::kLockstepChain
                                : reliable ? omni::bus::qos::kLockstepStream
                                           : omni::bus::qos::kStream;
  const fdds::DataWriterQos wq =
      omni::bus::fastdds::writer_qos(stream, pub->get_default_datawriter_qos());
  const fdds::DataReaderQos rq = omni::bus::fastdds::reader_qos(stream.for_ordinary_reader(),
                                                                sub->get_default_datareader_qos());
  Listener listener;
  const bool is_pong = mode == "pong";
  auto* writer = pub->create_datawriter(is_pong ? pong_topic : ping_topic, wq);
  if (is_pong) listener.echo = writer;
  auto* reader = sub->create_datareader(is_pong ? ping_topic : pong_topic, rq, &listener);

  int rc = 0;
  if (is_pong) {
    // Runs until killed: the bench script ends it.
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  } else {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    for (;;) {
      fdds::PublicationMatchedStatus ws;
      fdds::SubscriptionMatchedStatus rs;
      writer->get_publication_matched_status(ws);
      reader->get_subscription_matched_status(rs);
      if (ws.current_count > 0 && rs.current_count > 0) break;
      if (std::chrono::steady_clock::now() > deadline) {
        std::cerr << "ping: no pong matched\n";
        return 1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const auto as_duration = [](double s) {
      return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(s));
    };
    listener.next_ping = writer;
    const auto start = std::chrono::steady_clock::now();
    const auto warm_end = start + as_duration(warmup);
    const auto end = warm_end + as_duration(seconds);
    if (closed_loop) {
      // A lost best-effort ping would stop the loop: after 10 ms without an echo, send anew.
      std::uint64_t seen = 0;
      listener.running = true;
      listener.send_ping();
      while (std::chrono::steady_clock::now() < end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        listener.measuring = std::chrono::steady_clock::now() >= warm_end;
        const std::uint64_t now_seen = listener.echoes;
        if (now_seen == seen) listener.send_ping();
        seen = now_seen;
      }
      listener.running = false;
      rate = static_cast<double>(listener.sent) / seconds;
    } else {
      const auto period = as_duration(1.0 / rate);
      auto next = start;
      while (next < end) {
        std::this_thread::sleep_until(next);
        listener.measuring = std::chrono::steady_clock::now() >= warm_end;
        listener.send_ping();
        next += period;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::lock_guard lock(listener.mutex);
    std::cout << omni::bench::latency_json(closed_loop ? "fastdds_raw_closed_loop" : "fastdds_raw",
                                           "fastdds", listener.rtt, listener.sent, rate,
                                           sizeof(Wire))
              << std::endl;
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return rc;
}
