#include "machine_reference.hpp"

#include <chrono>
#include <cstdint>

namespace omni::bench {

namespace {
using Clock = std::chrono::steady_clock;

// Each step depends on the last, so the chain cannot be shortened or vectorised; the volatile
// store keeps the compiler from dropping it, and keeping it out of line keeps it between the
// clock reads; the factors are read from volatiles so that the chain cannot be computed at
// compile time.
volatile double sink = 0.0;
volatile double factor = 0.999999;
volatile double offset = 1e-6;
[[gnu::noinline]] void chain(std::int64_t steps) {
  const double a = factor;
  const double b = offset;
  double x = 1.0;
  for (std::int64_t i = 0; i < steps; ++i) x = x * a + b;
  sink = x;
}

double best_ns(std::int64_t steps) {
  double best = 1e300;
  for (int k = 0; k < 200; ++k) {
    const auto t0 = Clock::now();
    chain(steps);
    const auto t1 = Clock::now();
    best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count());
  }
  return best;
}
}  // namespace

Interruptions scan_interruptions(double seconds, double threshold_ns) {
  std::vector<double> gaps;
  gaps.reserve(1 << 16);
  const auto start = Clock::now();
  const auto end =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  auto previous = start;
  double stolen_ns = 0.0;
  while (previous < end) {
    const auto now = Clock::now();
    const double gap = std::chrono::duration<double, std::nano>(now - previous).count();
    if (gap > threshold_ns) {
      gaps.push_back(gap);
      stolen_ns += gap;
    }
    previous = now;
  }
  const double wall = std::chrono::duration<double>(previous - start).count();
  Interruptions out{wall, static_cast<double>(gaps.size()) / wall, 0.0, 0.0,
                    stolen_ns / (wall * 1e9)};
  if (!gaps.empty()) {
    const Percentiles p = percentiles(std::move(gaps));
    out.p50_ns = p.p50;
    out.p99_ns = p.p99;
  }
  return out;
}

std::vector<FixedWork> time_fixed_work(const std::vector<double>& lengths_ns, int samples) {
  // Steps per ns from a chain long enough that the clock's own cost is noise.
  const std::int64_t probe = 100000;
  const double steps_per_ns = static_cast<double>(probe) / best_ns(probe);
  std::vector<FixedWork> out;
  for (const double length : lengths_ns) {
    const auto steps = static_cast<std::int64_t>(length * steps_per_ns);
    out.push_back({length, time_calls(static_cast<std::size_t>(samples),
                                      [steps](std::size_t) { chain(steps); })});
  }
  return out;
}

}  // namespace omni::bench
