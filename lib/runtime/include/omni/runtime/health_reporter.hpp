#ifndef OMNI_RUNTIME_HEALTH_REPORTER_HPP
#define OMNI_RUNTIME_HEALTH_REPORTER_HPP

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

#include "omni/bus/node.hpp"
#include "omni/msg/health.hpp"
#include "omni/runtime/latency_stats.hpp"

namespace omni::runtime {

// Publishes a service's `health` once per period on the node's executor
// (DESIGN.md §3): name, pid, state, the schema hash this binary was built
// from, loop statistics and the last error. A state change goes out at once,
// carrying the figures of the last whole period: the loop rate and latency
// percentiles are taken once per period only, so a service whose state detail
// changes often (hal-sim: every 100 ms) still reports percentiles of a full
// second of samples, not of the few since the previous state change.
class HealthReporter {
 public:
  HealthReporter(bus::Node& node, std::string service,
                 std::chrono::nanoseconds period = std::chrono::seconds(1));

  void set_state(std::uint8_t state, std::string_view detail = {});
  void set_error(std::string_view error);
  void count_loop() { ++loop_count_; }
  void count_rejected(std::uint64_t n = 1) { rejected_ += n; }
  void record_latency_ns(std::uint64_t ns) { latency_.record(ns); }

  std::uint8_t state() const { return health_.state; }
  const msg::Health& last() const { return health_; }
  // Sends the current health now (also used on shutdown, with STOPPING).
  void publish_now();

 private:
  void take_period_figures(std::uint64_t now);

  bus::Node& node_;
  bus::Publisher<msg::Health> pub_;
  msg::Health health_{};
  std::uint64_t start_ns_;
  std::uint64_t loop_count_ = 0;
  std::uint64_t last_loop_count_ = 0;
  std::uint64_t last_period_ns_ = 0;
  std::uint64_t rejected_ = 0;
  std::uint64_t seq_ = 0;
  LatencyStats latency_;
};

}  // namespace omni::runtime

#endif
