#include "omni/launch/health_watch.hpp"

#include "omni/bus/topics.hpp"
#include "omni/msg/health.hpp"

namespace omni::launch {

bool counts_as_healthy(std::uint8_t state) {
  return state == msg::SERVICE_OK || state == msg::SERVICE_DEGRADED ||
         state == msg::SERVICE_NOT_IMPLEMENTED;
}

HealthWatch::HealthWatch(bus::NodeOptions options)
    : node_(std::make_unique<bus::Node>("launch", std::move(options))) {
  node_->subscribe(bus::topics::health, [this](const msg::Health& h) {
    std::lock_guard lock(mutex_);
    seen_[static_cast<pid_t>(h.pid)] =
        HealthSeen{std::string(h.service.view()), h.state, h.restarts};
  });
  spinner_ = std::thread([this] { node_->spin(); });
}

HealthWatch::~HealthWatch() {
  node_->stop();
  spinner_.join();
}

std::optional<HealthSeen> HealthWatch::latest(pid_t pid) const {
  std::lock_guard lock(mutex_);
  const auto it = seen_.find(pid);
  if (it == seen_.end()) return std::nullopt;
  return it->second;
}

void HealthWatch::forget(pid_t pid) {
  std::lock_guard lock(mutex_);
  seen_.erase(pid);
}

}  // namespace omni::launch
