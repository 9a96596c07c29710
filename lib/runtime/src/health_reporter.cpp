#include "omni/runtime/health_reporter.hpp"

#include <unistd.h>

#include <cstdlib>

#include "omni/bus/topics.hpp"
#include "omni/msg/schema.hpp"
#include "omni/runtime/monotonic_clock.hpp"

namespace omni::runtime {

HealthReporter::HealthReporter(bus::Node& node, std::string service,
                               std::chrono::nanoseconds period)
    : node_(node), pub_(node.publish(bus::topics::health)), start_ns_(monotonic_ns()) {
  health_.service.assign(service);
  health_.pid = static_cast<std::int32_t>(::getpid());
  health_.state = msg::SERVICE_STARTING;
  health_.schema_hash.assign(msg::schema_hash());
  health_.backend.assign(bus::to_string(node.options().backend));
  // A supervisor that restarts a service tells it how often (omni-launch).
  if (const char* restarts = std::getenv("OMNI_RESTART_COUNT")) {
    health_.restarts = static_cast<std::uint32_t>(std::strtoul(restarts, nullptr, 10));
  }
  last_period_ns_ = start_ns_;
  node.executor().add_timer(period, [this] {
    take_period_figures(monotonic_ns());
    publish_now();
  });
}

void HealthReporter::set_state(std::uint8_t state, std::string_view detail) {
  const bool changed = state != health_.state || detail != health_.detail.view();
  health_.state = state;
  health_.detail.assign(detail);
  if (changed) publish_now();
}

void HealthReporter::set_error(std::string_view error) {
  health_.last_error.assign(error);
}

void HealthReporter::take_period_figures(std::uint64_t now) {
  const double dt = static_cast<double>(now - last_period_ns_) * 1e-9;
  health_.loop_rate_hz = dt > 0 ? static_cast<double>(loop_count_ - last_loop_count_) / dt : 0.0;
  last_loop_count_ = loop_count_;
  last_period_ns_ = now;
  const LatencyStats::Summary s = latency_.take();
  health_.latency_p50_ns = s.p50;
  health_.latency_p99_ns = s.p99;
  health_.latency_max_ns = s.max;
}

void HealthReporter::publish_now() {
  const std::uint64_t now = monotonic_ns();
  health_.hdr.stamp_ns = now;
  health_.hdr.origin_ns = now;
  health_.hdr.seq = ++seq_;
  health_.hdr.clock_id = 0;
  health_.uptime_ns = now - start_ns_;
  health_.loop_count = loop_count_;
  // A sample that would not decode never reached the service's checks, but was an input refused.
  health_.rejected_inputs = rejected_ + node_.events().undecodable;
  pub_.write(health_);
}

}  // namespace omni::runtime
