// Cyclone DDS 0.10 backend. The contract's types hold no pointers (bounded
// strings are char arrays), so one zeroed wire sample per endpoint is enough
// and dds_take copies into it without loans or allocation.
#include <dds/dds.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "../../participant.hpp"
#include "type_ops.hpp"

namespace omni::bus::detail {
namespace {

dds_duration_t to_duration(std::chrono::nanoseconds ns) {
  return ns.count() <= 0 ? DDS_INFINITY : static_cast<dds_duration_t>(ns.count());
}

const char* policy_name(uint32_t id) {
  switch (id) {
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "durability";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "data representation";
    default:
      return "other";
  }
}

struct QosHandle {
  explicit QosHandle(const Qos& qos, std::uint32_t depth) : q(dds_create_qos()) {
    dds_qset_reliability(q,
                         qos.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                                   : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(100));
    dds_qset_durability(q, qos.durability == Durability::kTransientLocal
                               ? DDS_DURABILITY_TRANSIENT_LOCAL
                               : DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, static_cast<int32_t>(depth));
    // What a transient-local writer keeps for late joiners is its durability service's history,
    // not its own, and that defaults to the newest sample only: a recorder joining a Cyclone
    // writer would be sent one sample where a Fast DDS writer sends the stream's whole depth.
    if (qos.durability == Durability::kTransientLocal) {
      dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, static_cast<int32_t>(depth),
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    }
    dds_qset_deadline(q, to_duration(qos.deadline));
    dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, to_duration(qos.liveliness_lease));
  }
  ~QosHandle() { dds_delete_qos(q); }
  QosHandle(const QosHandle&) = delete;
  QosHandle& operator=(const QosHandle&) = delete;
  dds_qos_t* q;
};

struct Listener {
  Listener() : l(dds_create_listener(nullptr)) {}
  ~Listener() { dds_delete_listener(l); }
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  dds_listener_t* l;
};

// Endpoints hold the participant too, so a handle that outlives its node
// still deletes its writer before the participant goes.
struct Core {
  dds_entity_t participant = 0;
  std::shared_ptr<EventSink> events;
  ~Core() {
    if (participant > 0) dds_delete(participant);
  }
};

class Writer final : public WriterBackend {
 public:
  Writer(std::string topic, const cyclone::TypeOps& ops, std::shared_ptr<Core> core)
      : topic_(std::move(topic)),
        ops_(ops),
        core_(std::move(core)),
        wire_(dds_alloc(ops_.descriptor->m_size)) {}
  ~Writer() override {
    if (writer_ > 0) dds_delete(writer_);
    dds_free(wire_);
  }

  void create(dds_entity_t topic, const Qos& qos) {
    QosHandle q(qos, qos.depth);
    Listener listener;
    dds_lset_offered_incompatible_qos_arg(listener.l, on_incompatible, this, false);
    dds_lset_offered_deadline_missed_arg(listener.l, on_deadline, this, false);
    dds_lset_liveliness_lost_arg(listener.l, on_liveliness_lost, this, false);
    writer_ = dds_create_writer(core_->participant, topic, q.q, listener.l);
    if (writer_ < 0) {
      throw std::runtime_error("Cyclone DDS could not create a writer on " + topic_ + ": " +
                               dds_strretcode(writer_));
    }
  }

  bool write(const void* plain) override {
    std::lock_guard lock(mutex_);  // a Publisher may be shared across threads by a user
    ops_.to_wire(plain, wire_);
    const dds_return_t rc = dds_write(writer_, wire_);
    if (rc == DDS_RETCODE_OK) return true;
    // Powers of two: the first refusal is seen at once, a flood stays readable.
    ++refused_;
    if ((refused_ & (refused_ - 1)) == 0) {
      spdlog::warn("{}: write refused ({} so far): {}", topic_, refused_, dds_strretcode(rc));
    }
    return false;
  }

  int matched_readers() const override {
    dds_publication_matched_status_t status{};
    dds_get_publication_matched_status(writer_, &status);
    return static_cast<int>(status.current_count);
  }

 private:
  static void on_incompatible(dds_entity_t, const dds_offered_incompatible_qos_status_t s,
                              void* self) {
    auto* w = static_cast<Writer*>(self);
    w->core_->events->incompatible_qos(w->topic_, "writer", policy_name(s.last_policy_id));
  }
  static void on_deadline(dds_entity_t, const dds_offered_deadline_missed_status_t, void* self) {
    auto* w = static_cast<Writer*>(self);
    w->core_->events->deadline_missed(w->topic_, "writer");
  }
  static void on_liveliness_lost(dds_entity_t, const dds_liveliness_lost_status_t, void* self) {
    auto* w = static_cast<Writer*>(self);
    w->core_->events->liveliness_changed(w->topic_, "this writer lost liveliness");
  }

  std::uint64_t refused_ = 0;
  std::string topic_;
  const cyclone::TypeOps& ops_;
  std::shared_ptr<Core> core_;
  void* wire_;
  std::mutex mutex_;
  dds_entity_t writer_ = 0;
};

class Reader final : public ReaderBackend {
 public:
  Reader(std::string topic, const cyclone::TypeOps& ops, std::shared_ptr<Core> core,
         std::function<void()> on_data)
      : topic_(std::move(topic)),
        ops_(ops),
        core_(std::move(core)),
        on_data_(std::move(on_data)),
        wire_(dds_alloc(ops_.descriptor->m_size)) {}
  ~Reader() override {
    // dds_delete waits for a listener call in progress, so on_data_ is not
    // used after this.
    if (reader_ > 0) dds_delete(reader_);
    dds_free(wire_);
  }

  void create(dds_entity_t topic, const Qos& qos) {
    QosHandle q(qos, qos.depth_for_reader());
    Listener listener;
    dds_lset_data_available_arg(listener.l, on_data_available, this, false);
    dds_lset_requested_incompatible_qos_arg(listener.l, on_incompatible, this, false);
    dds_lset_requested_deadline_missed_arg(listener.l, on_deadline, this, false);
    dds_lset_liveliness_changed_arg(listener.l, on_liveliness, this, false);
    reader_ = dds_create_reader(core_->participant, topic, q.q, listener.l);
    if (reader_ < 0) {
      throw std::runtime_error("Cyclone DDS could not create a reader on " + topic_ + ": " +
                               dds_strretcode(reader_));
    }
  }

  bool take(void* plain) override {
    if (reader_ <= 0) return false;
    void* buffers[1] = {wire_};
    dds_sample_info_t info;
    while (dds_take(reader_, buffers, &info, 1, 1) == 1) {
      if (!info.valid_data) continue;  // disposal notices carry no sample
      ops_.from_wire(wire_, plain);
      return true;
    }
    return false;
  }

  int matched_writers() const override {
    dds_subscription_matched_status_t status{};
    dds_get_subscription_matched_status(reader_, &status);
    return static_cast<int>(status.current_count);
  }

 private:
  static void on_data_available(dds_entity_t, void* self) {
    static_cast<Reader*>(self)->on_data_();
  }
  static void on_incompatible(dds_entity_t, const dds_requested_incompatible_qos_status_t s,
                              void* self) {
    auto* r = static_cast<Reader*>(self);
    r->core_->events->incompatible_qos(r->topic_, "reader", policy_name(s.last_policy_id));
  }
  static void on_deadline(dds_entity_t, const dds_requested_deadline_missed_status_t, void* self) {
    auto* r = static_cast<Reader*>(self);
    r->core_->events->deadline_missed(r->topic_, "reader");
  }
  static void on_liveliness(dds_entity_t, const dds_liveliness_changed_status_t s, void* self) {
    auto* r = static_cast<Reader*>(self);
    if (s.not_alive_count_change > 0) {
      r->core_->events->liveliness_changed(r->topic_, "a writer went silent");
    }
  }

  std::string topic_;
  const cyclone::TypeOps& ops_;
  std::shared_ptr<Core> core_;
  std::function<void()> on_data_;
  void* wire_;
  dds_entity_t reader_ = 0;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read Cyclone DDS profile " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A domain's configuration is fixed by whoever creates it first in the
// process, so it is created once, explicitly, with the project's profile.
void ensure_domain(const NodeOptions& options) {
  static std::mutex mutex;
  static std::set<int> created;
  std::lock_guard lock(mutex);
  if (created.count(options.domain) != 0) return;
  const std::string path = default_profile_path(options, "cyclonedds-host.xml");
  if (!path.empty()) {
    const dds_entity_t domain =
        dds_create_domain(static_cast<dds_domainid_t>(options.domain), read_file(path).c_str());
    if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET) {
      throw std::runtime_error("Cyclone DDS could not create domain " +
                               std::to_string(options.domain) + " from " + path + ": " +
                               dds_strretcode(domain));
    }
  }
  created.insert(options.domain);
}

class Participant final : public ParticipantBackend {
 public:
  Participant(const std::string& name, const NodeOptions& options,
              std::shared_ptr<EventSink> events)
      : core_(std::make_shared<Core>()) {
    core_->events = std::move(events);
    ensure_domain(options);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_entity_name(qos, name.c_str());
    core_->participant =
        dds_create_participant(static_cast<dds_domainid_t>(options.domain), qos, nullptr);
    dds_delete_qos(qos);
    if (core_->participant < 0) {
      const std::string reason = dds_strretcode(core_->participant);
      core_->participant = 0;
      throw std::runtime_error("Cyclone DDS could not create a participant on domain " +
                               std::to_string(options.domain) + ": " + reason);
    }
  }

  std::unique_ptr<WriterBackend> create_writer(const EndpointSpec& spec) override {
    std::lock_guard lock(mutex_);
    auto writer = std::make_unique<Writer>(spec.topic, *spec.type->cyclone, core_);
    writer->create(topic_for(spec), spec.qos);
    return writer;
  }

  std::unique_ptr<ReaderBackend> create_reader(const EndpointSpec& spec,
                                               std::function<void()> on_data) override {
    std::lock_guard lock(mutex_);
    auto reader =
        std::make_unique<Reader>(spec.topic, *spec.type->cyclone, core_, std::move(on_data));
    reader->create(topic_for(spec), spec.qos);
    return reader;
  }

 private:
  dds_entity_t topic_for(const EndpointSpec& spec) {
    auto it = topics_.find(spec.topic);
    if (it != topics_.end()) return it->second;
    const dds_entity_t topic = dds_create_topic(core_->participant, spec.type->cyclone->descriptor,
                                                spec.topic.c_str(), nullptr, nullptr);
    if (topic < 0) {
      throw std::runtime_error("Cyclone DDS could not create topic " + spec.topic + " of type " +
                               spec.type->type_name + ": " + dds_strretcode(topic));
    }
    return topics_.emplace(spec.topic, topic).first->second;
  }

  std::shared_ptr<Core> core_;
  std::mutex mutex_;
  std::map<std::string, dds_entity_t> topics_;
};

}  // namespace

std::unique_ptr<ParticipantBackend> make_cyclone_participant(const std::string& name,
                                                             const NodeOptions& options,
                                                             std::shared_ptr<EventSink> events) {
  return std::make_unique<Participant>(name, options, std::move(events));
}

}  // namespace omni::bus::detail
