#ifndef OMNI_RUNTIME_LATENCY_STATS_HPP
#define OMNI_RUNTIME_LATENCY_STATS_HPP

#include <array>
#include <cstddef>
#include <cstdint>

namespace omni::runtime {

// Percentiles over a window of recent samples, in fixed storage so recording
// in the pipeline never allocates. Oldest samples are overwritten.
class LatencyStats {
 public:
  static constexpr std::size_t kWindow = 4096;

  void record(std::uint64_t ns) {
    samples_[next_] = ns > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(ns);
    next_ = (next_ + 1) % kWindow;
    if (count_ < kWindow) ++count_;
  }
  struct Summary {
    std::uint32_t p50 = 0;
    std::uint32_t p99 = 0;
    std::uint32_t max = 0;
    std::size_t count = 0;
  };
  // Summarises and empties the window.
  Summary take();

 private:
  std::array<std::uint32_t, kWindow> samples_{};
  std::array<std::uint32_t, kWindow> scratch_{};
  std::size_t next_ = 0;
  std::size_t count_ = 0;
};

}  // namespace omni::runtime

#endif
