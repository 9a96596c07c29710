#ifndef OMNI_LAUNCH_HEALTH_WATCH_HPP
#define OMNI_LAUNCH_HEALTH_WATCH_HPP

#include <sys/types.h>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "omni/bus/node.hpp"

namespace omni::launch {

// What the last `health` sample of one process said.
struct HealthSeen {
  std::string service;
  std::uint8_t state = 0;
  std::uint32_t restarts = 0;
};

// True for the states a launcher may call up: OK, DEGRADED, and
// NOT_IMPLEMENTED (running and wired, its algorithm still to come).
bool counts_as_healthy(std::uint8_t state);

// Listens to `health` on its own thread and keeps the latest sample per pid.
// Keyed by pid, not name: a restarted service's fresh process must speak for
// itself, and a stale latched sample of the old pid must not.
class HealthWatch {
 public:
  explicit HealthWatch(bus::NodeOptions options);
  ~HealthWatch();
  HealthWatch(const HealthWatch&) = delete;
  HealthWatch& operator=(const HealthWatch&) = delete;

  std::optional<HealthSeen> latest(pid_t pid) const;
  void forget(pid_t pid);

 private:
  std::unique_ptr<bus::Node> node_;
  mutable std::mutex mutex_;
  std::map<pid_t, HealthSeen> seen_;
  std::thread spinner_;
};

}  // namespace omni::launch

#endif
