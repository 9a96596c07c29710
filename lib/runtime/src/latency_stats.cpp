#include "omni/runtime/latency_stats.hpp"

#include <algorithm>

namespace omni::runtime {

LatencyStats::Summary LatencyStats::take() {
  Summary s;
  s.count = count_;
  if (count_ == 0) return s;
  std::copy_n(samples_.begin(), count_, scratch_.begin());
  auto* begin = scratch_.data();
  auto* end = begin + count_;
  auto at = [&](double q) {
    auto* nth = begin + static_cast<std::size_t>(q * static_cast<double>(count_ - 1));
    std::nth_element(begin, nth, end);
    return *nth;
  };
  s.p50 = at(0.50);
  s.p99 = at(0.99);
  s.max = *std::max_element(begin, end);
  count_ = 0;
  next_ = 0;
  return s;
}

}  // namespace omni::runtime
