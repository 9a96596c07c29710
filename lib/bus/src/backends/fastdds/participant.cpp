// Fast DDS 2.9 backend. Samples are converted into one preallocated wire
// sample per endpoint, so steady-state publishing and taking do not allocate.
#include <spdlog/spdlog.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>

#include "../../participant.hpp"
#include "endpoint_qos.hpp"
#include "guarded_type.hpp"
#include "type_ops.hpp"

namespace omni::bus::detail {
namespace {

namespace dds = eprosima::fastdds::dds;

const char* policy_name(dds::QosPolicyId_t id) {
  switch (id) {
    case dds::DURABILITY_QOS_POLICY_ID:
      return "durability";
    case dds::DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case dds::LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case dds::RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case dds::OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case dds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "data representation";
    default:
      return "other";
  }
}

// The DDS entities of one participant. Endpoints hold it too, so a handle
// that outlives its node still deletes its writer before the participant goes.
struct Core {
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::shared_ptr<EventSink> events;
  ~Core() {
    if (participant == nullptr) return;
    participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
};

class Writer final : public WriterBackend, public dds::DataWriterListener {
 public:
  Writer(std::string topic, const fastdds::TypeOps& ops, dds::TypeSupport& type,
         std::shared_ptr<Core> core)
      : topic_(std::move(topic)),
        ops_(ops),
        type_(type),
        core_(std::move(core)),
        events_(*core_->events) {
    wire_ = type_->createData();
  }
  ~Writer() override {
    if (writer_ != nullptr) core_->publisher->delete_datawriter(writer_);
    type_->deleteData(wire_);
  }

  void attach(dds::DataWriter* writer) { writer_ = writer; }

  bool write(const void* plain) override {
    std::lock_guard lock(mutex_);  // a Publisher may be shared across threads by a user
    ops_.to_wire(plain, wire_);
    const ReturnCode_t rc = writer_->write(wire_, dds::HANDLE_NIL);
    if (rc == ReturnCode_t::RETCODE_OK) return true;
    // Powers of two: the first refusal is seen at once, a flood stays readable.
    ++refused_;
    if ((refused_ & (refused_ - 1)) == 0) {
      spdlog::warn("{}: write refused ({} so far, Fast DDS code {})", topic_, refused_, rc());
    }
    return false;
  }

  int matched_readers() const override {
    dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  void on_offered_incompatible_qos(dds::DataWriter*,
                                   const dds::OfferedIncompatibleQosStatus& s) override {
    events_.incompatible_qos(topic_, "writer", policy_name(s.last_policy_id));
  }
  void on_offered_deadline_missed(dds::DataWriter*,
                                  const eprosima::fastrtps::OfferedDeadlineMissedStatus&) override {
    events_.deadline_missed(topic_, "writer");
  }
  void on_liveliness_lost(dds::DataWriter*, const dds::LivelinessLostStatus&) override {
    events_.liveliness_changed(topic_, "this writer lost liveliness");
  }

 private:
  std::uint64_t refused_ = 0;
  std::string topic_;
  const fastdds::TypeOps& ops_;
  dds::TypeSupport type_;
  std::shared_ptr<Core> core_;
  EventSink& events_;
  void* wire_ = nullptr;
  std::mutex mutex_;
  dds::DataWriter* writer_ = nullptr;
};

constexpr int kMaxUndecodableInOneTake = 4096;

class Reader final : public ReaderBackend, public dds::DataReaderListener {
 public:
  Reader(std::string topic, const fastdds::TypeOps& ops, dds::TypeSupport& type,
         std::shared_ptr<Core> core, std::function<void()> on_data)
      : topic_(std::move(topic)),
        ops_(ops),
        type_(type),
        core_(std::move(core)),
        events_(*core_->events),
        on_data_(std::move(on_data)) {
    wire_ = type_->createData();
  }
  ~Reader() override {
    // Deleting the reader waits for a listener call in progress, so on_data_
    // is not used after this.
    if (reader_ != nullptr) core_->subscriber->delete_datareader(reader_);
    type_->deleteData(wire_);
  }

  void attach(dds::DataReader* reader) { reader_ = reader; }

  bool take(void* plain) override {
    if (reader_ == nullptr) return false;  // a listener call can precede attach()
    dds::SampleInfo info;
    fastdds::GuardedType::take_failures();  // whatever an earlier call on this thread left
    // Bounded only against a Fast DDS that kept such a sample: this one takes it out.
    for (int undecodable = 0; undecodable < kMaxUndecodableInOneTake;) {
      const ReturnCode_t rc = reader_->take_next_sample(wire_, &info);
      // Fast DDS drops a sample that will not decode and goes on to the next in the same call:
      // what it hands out, if anything, is the first that did decode.
      const int failed = fastdds::GuardedType::take_failures();
      if (failed > 0) events_.undecodable(topic_, static_cast<std::uint64_t>(failed));
      undecodable += failed;
      if (rc != ReturnCode_t::RETCODE_OK) {
        if (failed > 0) continue;  // the call ended on one: there may be more behind it
        return false;
      }
      if (!info.valid_data) continue;  // disposal notices carry no sample
      if (!fastdds::GuardedType::last_decoded()) continue;
      ops_.from_wire(wire_, plain);
      return true;
    }
    return false;
  }

  int matched_writers() const override {
    dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

  void on_data_available(dds::DataReader*) override { on_data_(); }
  void on_requested_incompatible_qos(dds::DataReader*,
                                     const dds::RequestedIncompatibleQosStatus& s) override {
    events_.incompatible_qos(topic_, "reader", policy_name(s.last_policy_id));
  }
  void on_requested_deadline_missed(
      dds::DataReader*, const eprosima::fastrtps::RequestedDeadlineMissedStatus&) override {
    events_.deadline_missed(topic_, "reader");
  }
  void on_liveliness_changed(dds::DataReader*,
                             const eprosima::fastrtps::LivelinessChangedStatus& s) override {
    if (s.not_alive_count_change > 0) events_.liveliness_changed(topic_, "a writer went silent");
  }

 private:
  std::string topic_;
  const fastdds::TypeOps& ops_;
  dds::TypeSupport type_;
  std::shared_ptr<Core> core_;
  EventSink& events_;
  std::function<void()> on_data_;
  void* wire_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

// Loads the project's host-only profile once per process, unless the user
// pointed Fast DDS at a file of their own (then its default profile applies).
const char* kProfileName = "omni_host";

bool use_project_profile(const NodeOptions& options) {
  static std::once_flag once;
  static bool loaded = false;
  std::call_once(once, [&] {
    const std::string path = default_profile_path(options, "fastdds-host.xml");
    if (path.empty()) return;
    if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) !=
        ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("Fast DDS could not load profile file " + path);
    }
    loaded = true;
  });
  return loaded;
}

class Participant final : public ParticipantBackend {
 public:
  Participant(const std::string& name, const NodeOptions& options,
              std::shared_ptr<EventSink> events)
      : core_(std::make_shared<Core>()) {
    core_->events = std::move(events);
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos qos = factory->get_default_participant_qos();
    if (use_project_profile(options) &&
        factory->get_participant_qos_from_profile(kProfileName, qos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error(std::string("Fast DDS profile file has no participant profile '") +
                               kProfileName + "'");
    }
    qos.name(name);
    core_->participant = factory->create_participant(options.domain, qos);
    if (core_->participant == nullptr) {
      throw std::runtime_error("Fast DDS could not create a participant on domain " +
                               std::to_string(options.domain));
    }
    core_->publisher = core_->participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    core_->subscriber = core_->participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  }

  std::unique_ptr<WriterBackend> create_writer(const EndpointSpec& spec) override {
    std::lock_guard lock(mutex_);
    auto [topic, type] = topic_for(spec);
    auto writer = std::make_unique<Writer>(spec.topic, *spec.type->fastdds, type, core_);
    const dds::DataWriterQos qos =
        fastdds::writer_qos(spec.qos, core_->publisher->get_default_datawriter_qos());
    dds::DataWriter* dw = core_->publisher->create_datawriter(topic, qos, writer.get());
    if (dw == nullptr)
      throw std::runtime_error("Fast DDS could not create a writer on " + spec.topic);
    writer->attach(dw);
    return writer;
  }

  std::unique_ptr<ReaderBackend> create_reader(const EndpointSpec& spec,
                                               std::function<void()> on_data) override {
    std::lock_guard lock(mutex_);
    auto [topic, type] = topic_for(spec);
    auto reader =
        std::make_unique<Reader>(spec.topic, *spec.type->fastdds, type, core_, std::move(on_data));
    const dds::DataReaderQos qos =
        fastdds::reader_qos(spec.qos, core_->subscriber->get_default_datareader_qos());
    dds::DataReader* dr = core_->subscriber->create_datareader(topic, qos, reader.get());
    if (dr == nullptr)
      throw std::runtime_error("Fast DDS could not create a reader on " + spec.topic);
    reader->attach(dr);
    return reader;
  }

 private:
  std::pair<dds::Topic*, dds::TypeSupport&> topic_for(const EndpointSpec& spec) {
    auto type_it = types_.find(spec.type->type_name);
    if (type_it == types_.end()) {
      dds::TypeSupport type(new fastdds::GuardedType(spec.type->fastdds->make_type()));
      type.register_type(core_->participant, spec.type->type_name);
      type_it = types_.emplace(spec.type->type_name, type).first;
    }
    auto topic_it = topics_.find(spec.topic);
    if (topic_it == topics_.end()) {
      dds::Topic* topic = core_->participant->create_topic(spec.topic, spec.type->type_name,
                                                           dds::TOPIC_QOS_DEFAULT);
      if (topic == nullptr) {
        throw std::runtime_error("Fast DDS could not create topic " + spec.topic + " of type " +
                                 spec.type->type_name);
      }
      topic_it = topics_.emplace(spec.topic, topic).first;
    }
    return {topic_it->second, type_it->second};
  }

  std::shared_ptr<Core> core_;
  std::mutex mutex_;
  std::map<std::string, dds::TypeSupport> types_;
  std::map<std::string, dds::Topic*> topics_;
};

}  // namespace

std::unique_ptr<ParticipantBackend> make_fastdds_participant(const std::string& name,
                                                             const NodeOptions& options,
                                                             std::shared_ptr<EventSink> events) {
  return std::make_unique<Participant>(name, options, std::move(events));
}

}  // namespace omni::bus::detail
