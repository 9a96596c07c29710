#include "omni/ctl/graph_status.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>

namespace omni::ctl {

GraphStatus::GraphStatus(std::string own_schema_hash, std::chrono::milliseconds stale_after,
                         std::chrono::milliseconds forget_after)
    : own_hash_(std::move(own_schema_hash)),
      stale_after_(stale_after),
      forget_after_(forget_after) {}

void GraphStatus::on_health(const msg::Health& health, SteadyTime now) {
  entries_[{std::string(health.service.view()), health.pid}] = Entry{health, now};
  std::erase_if(entries_, [&](const auto& kv) { return now - kv.second.heard > forget_after_; });
}

std::vector<ServiceRow> GraphStatus::rows(SteadyTime now) const {
  std::vector<ServiceRow> out;
  for (const auto& [key, e] : entries_) {
    const auto age = now - e.heard;
    if (age > forget_after_) continue;
    ServiceRow r;
    r.service = key.first;
    r.pid = key.second;
    r.backend = std::string(e.health.backend.view());
    r.state = e.health.state;
    r.detail = std::string(e.health.detail.view());
    r.last_error = std::string(e.health.last_error.view());
    r.schema_hash = std::string(e.health.schema_hash.view());
    r.age_s = std::chrono::duration<double>(age).count();
    r.loop_rate_hz = e.health.loop_rate_hz;
    r.rejected_inputs = e.health.rejected_inputs;
    r.restarts = e.health.restarts;
    r.fresh = age <= stale_after_ && e.health.state != msg::SERVICE_STOPPING;
    r.healthy = r.fresh && (e.health.state == msg::SERVICE_OK ||
                            e.health.state == msg::SERVICE_NOT_IMPLEMENTED);
    r.schema_mismatch = r.schema_hash != own_hash_;
    out.push_back(std::move(r));
  }
  return out;
}

int GraphStatus::healthy_count(SteadyTime now) const {
  const auto r = rows(now);
  return static_cast<int>(
      std::count_if(r.begin(), r.end(), [](const auto& x) { return x.healthy; }));
}

bool GraphStatus::schema_mismatch(SteadyTime now) const {
  std::set<std::string> hashes;
  for (const auto& r : rows(now)) {
    if (!r.fresh) continue;
    if (r.schema_mismatch) return true;
    hashes.insert(r.schema_hash);
  }
  return hashes.size() > 1;
}

const char* state_name(std::uint8_t state) {
  switch (state) {
    case msg::SERVICE_STARTING:
      return "starting";
    case msg::SERVICE_OK:
      return "ok";
    case msg::SERVICE_DEGRADED:
      return "degraded";
    case msg::SERVICE_NOT_IMPLEMENTED:
      return "not-implemented";
    case msg::SERVICE_ERROR:
      return "error";
    case msg::SERVICE_STOPPING:
      return "stopping";
    default:
      return "unknown";
  }
}

std::string format_table(const std::vector<ServiceRow>& rows, const std::string& own_hash) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%-16s %8s %-10s %-16s %7s %8s %-18s %s\n", "SERVICE", "PID",
                "DDS", "STATE", "AGE", "RATE", "SCHEMA", "DETAIL");
  out << line;
  bool any_mismatch = false;
  for (const auto& r : rows) {
    const std::string state = r.fresh ? state_name(r.state) : std::string("STALE");
    const std::string schema = r.schema_hash + (r.schema_mismatch ? " !" : "");
    any_mismatch = any_mismatch || r.schema_mismatch;
    std::string detail = r.detail;
    if (!r.last_error.empty()) detail += " | error: " + r.last_error;
    if (r.restarts > 0) detail += " | restarts: " + std::to_string(r.restarts);
    std::snprintf(line, sizeof line, "%-16s %8d %-10s %-16s %6.1fs %7.0fHz %-18s %s\n",
                  r.service.c_str(), r.pid, r.backend.c_str(), state.c_str(), r.age_s,
                  r.loop_rate_hz, schema.c_str(), detail.c_str());
    out << line;
  }
  if (rows.empty()) out << "(no service heard)\n";
  if (any_mismatch) {
    out << "SCHEMA MISMATCH: rows marked with '!' were built from other IDL than this omnictl ("
        << own_hash << "); arming needs a graph that agrees\n";
  }
  return out.str();
}

}  // namespace omni::ctl
