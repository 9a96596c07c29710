#ifndef OMNI_CTL_GRAPH_STATUS_HPP
#define OMNI_CTL_GRAPH_STATUS_HPP

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "omni/msg/health.hpp"

namespace omni::ctl {

using SteadyTime = std::chrono::steady_clock::time_point;

struct ServiceRow {
  std::string service;
  int pid = 0;
  std::string backend;
  std::uint8_t state = 0;
  std::string detail;
  std::string last_error;
  std::string schema_hash;
  double age_s = 0.0;
  double loop_rate_hz = 0.0;
  std::uint64_t rejected_inputs = 0;
  std::uint32_t restarts = 0;
  bool fresh = false;            // heard within the staleness limit
  bool healthy = false;          // fresh and OK (or honestly NOT_IMPLEMENTED)
  bool schema_mismatch = false;  // built from other IDL than this omnictl
};

// The graph as its health messages show it: one row per (service, pid).
// Age is measured on this process's steady clock at arrival, since omnictl
// judges liveness, not data time.
class GraphStatus {
 public:
  explicit GraphStatus(std::string own_schema_hash,
                       std::chrono::milliseconds stale_after = std::chrono::seconds(3),
                       std::chrono::milliseconds forget_after = std::chrono::seconds(30));

  void on_health(const msg::Health& health, SteadyTime now);
  std::vector<ServiceRow> rows(SteadyTime now) const;

  int healthy_count(SteadyTime now) const;
  // True when a fresh service was built from other IDL than this omnictl, or
  // fresh services disagree among themselves.
  bool schema_mismatch(SteadyTime now) const;
  const std::string& own_schema_hash() const { return own_hash_; }

 private:
  struct Entry {
    msg::Health health;
    SteadyTime heard;
  };
  std::string own_hash_;
  std::chrono::milliseconds stale_after_;
  std::chrono::milliseconds forget_after_;
  std::map<std::pair<std::string, int>, Entry> entries_;
};

const char* state_name(std::uint8_t state);
std::string format_table(const std::vector<ServiceRow>& rows, const std::string& own_hash);

}  // namespace omni::ctl

#endif
