#ifndef OMNI_BUS_SRC_PARTICIPANT_HPP
#define OMNI_BUS_SRC_PARTICIPANT_HPP

// The seam between the typed front end and a DDS implementation. Each backend
// implements these three interfaces over its own generated wire types; the
// front end moves plain structs through `const void*` that the backend's
// generated TypeOps cast back.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "omni/bus/events.hpp"
#include "omni/bus/options.hpp"
#include "omni/bus/qos.hpp"
#include "omni/bus/type_support.hpp"

namespace omni::bus::detail {

class WriterBackend {
 public:
  virtual ~WriterBackend() = default;
  virtual bool write(const void* plain_sample) = 0;
  virtual int matched_readers() const = 0;
};

class ReaderBackend {
 public:
  virtual ~ReaderBackend() = default;
  // Takes the oldest valid sample into *plain_sample; false when none is left.
  virtual bool take(void* plain_sample) = 0;
  virtual int matched_writers() const = 0;
};

struct EndpointSpec {
  std::string topic;
  Qos qos;
  const TypeSupport* type;
};

// Counts DDS status events and logs them (incompatible QoS as an error,
// deadline missed and liveliness changes as warnings). Called from DDS threads.
class EventSink {
 public:
  explicit EventSink(std::string node_name);
  void incompatible_qos(const std::string& topic, const char* side, const char* policy);
  void deadline_missed(const std::string& topic, const char* side);
  void liveliness_changed(const std::string& topic, const char* what);
  // Called on DDS threads with the samples one take dropped; logs at most once a second.
  void undecodable(const std::string& topic, std::uint64_t dropped);
  EventCounts counts() const;

 private:
  std::string node_name_;
  std::atomic<std::uint64_t> incompatible_qos_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::atomic<std::uint64_t> liveliness_changed_{0};
  std::atomic<std::uint64_t> undecodable_{0};
  std::atomic<std::int64_t> undecodable_logged_ns_{0};
};

class ParticipantBackend {
 public:
  virtual ~ParticipantBackend() = default;
  virtual std::unique_ptr<WriterBackend> create_writer(const EndpointSpec& spec) = 0;
  virtual std::unique_ptr<ReaderBackend> create_reader(const EndpointSpec& spec,
                                                       std::function<void()> on_data) = 0;
};

std::unique_ptr<ParticipantBackend> make_fastdds_participant(const std::string& name,
                                                             const NodeOptions& options,
                                                             std::shared_ptr<EventSink> events);
std::unique_ptr<ParticipantBackend> make_cyclone_participant(const std::string& name,
                                                             const NodeOptions& options,
                                                             std::shared_ptr<EventSink> events);

// The profile file a backend should load, or "" when its vendor variable is set.
std::string default_profile_path(const NodeOptions& options, const char* file_name);

}  // namespace omni::bus::detail

#endif  // OMNI_BUS_SRC_PARTICIPANT_HPP
