#include "omni/bus/node.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <stdexcept>

#include "participant.hpp"

namespace omni::bus {

struct Subscription::State {
  std::unique_ptr<detail::ReaderBackend> reader;
  std::shared_ptr<void> sample;  // the plain struct each take fills
  std::function<void(const void*)> callback;
  std::uint64_t received = 0;  // written on the spinning thread only
};

int Subscription::matched() const {
  return state_ && state_->reader ? state_->reader->matched_writers() : 0;
}

std::uint64_t Subscription::received() const {
  return state_ ? state_->received : 0;
}

Node::Node(std::string name, NodeOptions options)
    : name_(std::move(name)),
      options_(std::move(options)),
      executor_(options_.inline_dispatch ? Executor::Dispatch::kInline
                                         : Executor::Dispatch::kSpinThread),
      events_(std::make_shared<detail::EventSink>(name_)) {
  if (options_.domain < 0 || options_.domain > kMaxDomainId) {
    throw std::invalid_argument("domain id " + std::to_string(options_.domain) + " outside [0, " +
                                std::to_string(kMaxDomainId) + "]");
  }
  participant_ = options_.backend == Backend::kCycloneDds
                     ? detail::make_cyclone_participant(name_, options_, events_)
                     : detail::make_fastdds_participant(name_, options_, events_);
}

Node::~Node() {
  // A Subscription handle may outlive the node; its reader must not, because
  // the reader's listener notifies this node's executor.
  for (auto& state : subscriptions_) state->reader.reset();
  subscriptions_.clear();
  participant_.reset();
}

EventCounts Node::events() const {
  return events_->counts();
}

std::shared_ptr<detail::WriterBackend> Node::create_writer(const char* topic, const Qos& qos,
                                                           const TypeSupport& type) {
  return participant_->create_writer(detail::EndpointSpec{topic, qos, &type});
}

Subscription Node::create_reader(const char* topic, const Qos& qos, const TypeSupport& type,
                                 std::shared_ptr<void> sample,
                                 std::function<void(const void*)> callback) {
  auto state = std::make_shared<Subscription::State>();
  state->sample = std::move(sample);
  state->callback = std::move(callback);
  Subscription::State* raw = state.get();
  const Executor::SourceId id = executor_.add_source([raw] {
    while (raw->reader->take(raw->sample.get())) {
      ++raw->received;
      raw->callback(raw->sample.get());
    }
  });
  Executor* executor = &executor_;
  state->reader = participant_->create_reader(detail::EndpointSpec{topic, qos, &type},
                                              [executor, id] { executor->notify(id); });
  // Samples that matched before the listener was attached are not announced.
  executor_.notify(id);
  subscriptions_.push_back(state);
  return Subscription(state);
}

namespace detail {

bool write_sample(WriterBackend* writer, const void* sample) {
  return writer->write(sample);
}

int matched_readers(const WriterBackend* writer) {
  return writer->matched_readers();
}

EventSink::EventSink(std::string node_name) : node_name_(std::move(node_name)) {}

void EventSink::incompatible_qos(const std::string& topic, const char* side, const char* policy) {
  ++incompatible_qos_;
  spdlog::error(
      "[{}] incompatible QoS on '{}' ({} side, policy {}): a foreign participant "
      "declared this topic differently and will not match",
      node_name_, topic, side, policy);
}

void EventSink::deadline_missed(const std::string& topic, const char* side) {
  ++deadline_missed_;
  spdlog::warn("[{}] deadline missed on '{}' ({} side)", node_name_, topic, side);
}

void EventSink::liveliness_changed(const std::string& topic, const char* what) {
  ++liveliness_changed_;
  spdlog::warn("[{}] liveliness on '{}': {}", node_name_, topic, what);
}

void EventSink::undecodable(const std::string& topic, std::uint64_t dropped) {
  const std::uint64_t n = undecodable_ += dropped;
  // A writer sending garbage at 1 kHz must not turn the log into its echo.
  const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::steady_clock::now().time_since_epoch())
                               .count();
  std::int64_t last = undecodable_logged_ns_.load();
  if (last != 0 && now - last < 1'000'000'000) return;
  if (!undecodable_logged_ns_.compare_exchange_strong(last, now)) return;
  spdlog::warn("[{}] a sample on '{}' would not decode and was dropped ({} so far)", node_name_,
               topic, n);
}

EventCounts EventSink::counts() const {
  return EventCounts{incompatible_qos_.load(), deadline_missed_.load(), liveliness_changed_.load(),
                     undecodable_.load()};
}

}  // namespace detail
}  // namespace omni::bus
