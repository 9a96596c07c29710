#ifndef OMNI_BUS_NODE_HPP
#define OMNI_BUS_NODE_HPP

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "omni/bus/events.hpp"
#include "omni/bus/executor.hpp"
#include "omni/bus/foreign_topic.hpp"
#include "omni/bus/options.hpp"
#include "omni/bus/topic.hpp"
#include "omni/msg/type_support.hpp"

namespace omni::bus {

namespace detail {
class ParticipantBackend;
class WriterBackend;
class ReaderBackend;
class EventSink;
struct EndpointSpec;
}  // namespace detail

template <class T>
class Publisher {
 public:
  Publisher() = default;
  // Returns false when the backend refused the sample (it is logged there).
  bool write(const T& sample) { return write_erased(writer_.get(), &sample); }
  int matched() const { return matched_erased(writer_.get()); }
  explicit operator bool() const { return writer_ != nullptr; }

 private:
  friend class Node;
  explicit Publisher(std::shared_ptr<detail::WriterBackend> writer) : writer_(std::move(writer)) {}
  static bool write_erased(detail::WriterBackend* writer, const void* sample);
  static int matched_erased(const detail::WriterBackend* writer);
  std::shared_ptr<detail::WriterBackend> writer_;
};

// Handle to a subscription; the node keeps it alive, the handle only observes.
class Subscription {
 public:
  Subscription() = default;
  int matched() const;
  std::uint64_t received() const;

 private:
  friend class Node;
  struct State;
  explicit Subscription(std::shared_ptr<State> state) : state_(std::move(state)) {}
  std::shared_ptr<State> state_;
};

// One DDS participant on the backend chosen at run time, and the executor
// that runs all of its callbacks on the thread that spins it.
class Node {
 public:
  Node(std::string name, NodeOptions options);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  template <class T>
  Publisher<T> publish(const Topic<T>& topic) {
    return Publisher<T>(create_writer(topic.name, topic.qos(options_.profile), support<T>()));
  }

  template <class T, class F>
  requires std::is_invocable_v<F&, const T&> Subscription subscribe(const Topic<T>& topic,
                                                                    F&& callback) {
    // One sample, preallocated; each take converts into it in place.
    std::function<void(const void*)> erased =
        [cb = std::forward<F>(callback)](const void* sample) mutable {
          cb(*static_cast<const T*>(sample));
        };
    return create_reader(topic.name, reader_qos(topic.qos(options_.profile)), support<T>(),
                         std::make_shared<T>(), std::move(erased));
  }

  // Foreign topics (PX4, ROS 2): the type's support is found by ADL in its
  // own namespace (omni/foreign/<set>.hpp), the QoS is the topic's own.
  template <class T>
  Publisher<T> publish(const ForeignTopic<T>& topic) {
    return Publisher<T>(create_writer(topic.name.c_str(), topic.writer, support<T>()));
  }

  template <class T, class F>
  requires std::is_invocable_v<F&, const T&> Subscription subscribe(const ForeignTopic<T>& topic,
                                                                    F&& callback) {
    std::function<void(const void*)> erased =
        [cb = std::forward<F>(callback)](const void* sample) mutable {
          cb(*static_cast<const T*>(sample));
        };
    return create_reader(topic.name.c_str(), topic.reader, support<T>(), std::make_shared<T>(),
                         std::move(erased));
  }

  Qos reader_qos(Qos q) const {
    if (q.reliability == Reliability::kReliable && options_.min_reader_depth > q.depth_for_reader())
      q.reader_depth = options_.min_reader_depth;
    return options_.late_joiner_history ? q.for_recorder() : q.for_ordinary_reader();
  }

  void spin() { executor_.spin(); }
  bool spin_once(std::chrono::nanoseconds timeout) { return executor_.spin_once(timeout); }
  void stop() { executor_.stop(); }
  Executor& executor() { return executor_; }

  const std::string& name() const { return name_; }
  const NodeOptions& options() const { return options_; }
  EventCounts events() const;

 private:
  template <class T>
  static const TypeSupport& support() {
    return type_support(static_cast<const T*>(nullptr));
  }
  std::shared_ptr<detail::WriterBackend> create_writer(const char* topic, const Qos& qos,
                                                       const TypeSupport& type);
  Subscription create_reader(const char* topic, const Qos& qos, const TypeSupport& type,
                             std::shared_ptr<void> sample,
                             std::function<void(const void*)> callback);

  std::string name_;
  NodeOptions options_;
  Executor executor_;
  std::shared_ptr<detail::EventSink> events_;
  std::unique_ptr<detail::ParticipantBackend> participant_;
  std::vector<std::shared_ptr<Subscription::State>> subscriptions_;
};

namespace detail {
bool write_sample(WriterBackend* writer, const void* sample);
int matched_readers(const WriterBackend* writer);
}  // namespace detail

template <class T>
bool Publisher<T>::write_erased(detail::WriterBackend* writer, const void* sample) {
  return writer != nullptr && detail::write_sample(writer, sample);
}

template <class T>
int Publisher<T>::matched_erased(const detail::WriterBackend* writer) {
  return writer != nullptr ? detail::matched_readers(writer) : 0;
}

}  // namespace omni::bus

#endif  // OMNI_BUS_NODE_HPP
