#ifndef OMNI_BENCH_LATENCY_SUMMARY_HPP
#define OMNI_BENCH_LATENCY_SUMMARY_HPP

#include <cstdint>
#include <string>
#include <vector>

namespace omni::bench {

// Round-trip samples in ns, reported as JSON with the one-way figure (half
// the round trip, as ddsperf prints it) next to it.
std::string latency_json(const std::string& name, const std::string& backend,
                         std::vector<std::uint64_t> rtt_ns, std::uint64_t sent, double rate_hz,
                         std::size_t sample_bytes);

}  // namespace omni::bench

#endif
