#include "latency_summary.hpp"

#include <algorithm>
#include <cstdio>

namespace omni::bench {

std::string latency_json(const std::string& name, const std::string& backend,
                         std::vector<std::uint64_t> rtt_ns, std::uint64_t sent, double rate_hz,
                         std::size_t sample_bytes) {
  std::sort(rtt_ns.begin(), rtt_ns.end());
  auto pct = [&](double q) -> double {
    if (rtt_ns.empty()) return 0.0;
    return static_cast<double>(rtt_ns[static_cast<std::size_t>(q * (rtt_ns.size() - 1))]) * 1e-3;
  };
  const double max = rtt_ns.empty() ? 0.0 : static_cast<double>(rtt_ns.back()) * 1e-3;
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "{\"name\": \"%s\", \"backend\": \"%s\", \"rate_hz\": %.0f, \"sample_bytes\": %zu, "
                "\"sent\": %llu, \"received\": %zu, "
                "\"rtt_us\": {\"p50\": %.2f, \"p90\": %.2f, \"p99\": %.2f, \"max\": %.2f}, "
                "\"one_way_us\": {\"p50\": %.2f, \"p99\": %.2f, \"max\": %.2f}}",
                name.c_str(), backend.c_str(), rate_hz, sample_bytes,
                static_cast<unsigned long long>(sent), rtt_ns.size(), pct(0.5), pct(0.9), pct(0.99),
                max, pct(0.5) / 2, pct(0.99) / 2, max / 2);
  return buf;
}

}  // namespace omni::bench
