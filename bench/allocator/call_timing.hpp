#ifndef OMNI_BENCH_ALLOCATOR_CALL_TIMING_HPP
#define OMNI_BENCH_ALLOCATOR_CALL_TIMING_HPP

// Per-call timing shared by the allocators and the machine reference, so that both are measured
// the same way: each call timed on its own with steady_clock (about 20-30 ns of the figure is the
// clock), the workload run three times, and each input keeping its fastest time ("best_of_3").
// On a shared machine an interruption lands in one pass, not in all three, so the best-of-3
// percentiles show the call's own worst case and the first pass what the machine adds to it.

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

namespace omni::bench {

struct Percentiles {
  double p50, p99, p999, max;
};

inline Percentiles percentiles(std::vector<double> ns) {
  std::sort(ns.begin(), ns.end());
  const auto at = [&](double q) {
    return ns[std::min(ns.size() - 1,
                       static_cast<std::size_t>(q * static_cast<double>(ns.size())))];
  };
  return {at(0.5), at(0.99), at(0.999), ns.back()};
}

struct Timing {
  Percentiles first;      // the first pass, each call once
  Percentiles best_of_3;  // each input's fastest of three passes
};

// call(k) runs input k of `count`; 100 unmeasured calls warm caches and branch predictors first.
template <typename Call>
Timing time_calls(std::size_t count, Call&& call) {
  std::vector<double> first;
  std::vector<double> best(count, 1e300);
  first.reserve(count);
  for (std::size_t warm = 0; warm < 100; ++warm) call(warm % count);
  for (int pass = 0; pass < 3; ++pass) {
    for (std::size_t k = 0; k < count; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      call(k);
      const auto t1 = std::chrono::steady_clock::now();
      const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
      if (pass == 0) first.push_back(ns);
      best[k] = std::min(best[k], ns);
    }
  }
  return {percentiles(std::move(first)), percentiles(std::move(best))};
}

}  // namespace omni::bench

#endif
