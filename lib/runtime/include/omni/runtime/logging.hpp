#ifndef OMNI_RUNTIME_LOGGING_HPP
#define OMNI_RUNTIME_LOGGING_HPP

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace omni::runtime {

// Makes the default spdlog logger carry the service name, at the level of
// --log-level, else OMNI_LOG_LEVEL, else info. Throws std::invalid_argument
// naming OMNI_LOG_LEVEL when the variable holds an unknown level.
void init_logging(std::string_view service, std::string_view level_flag);

// At most one message per period for a repeating condition (bad input, a
// missed step), with the count of what was held back, so a flood of bad
// messages can neither fill the disk nor hide.
class RateLimitedLog {
 public:
  explicit RateLimitedLog(std::chrono::nanoseconds period = std::chrono::seconds(1))
      : period_(period) {}

  // True when it printed (false: counted among the suppressed).
  template <class... Args>
  bool warn(spdlog::format_string_t<Args...> fmt, Args&&... args) {
    const auto now = std::chrono::steady_clock::now();
    ++total_;
    if (logged_once_ && now - last_ < period_) {
      ++suppressed_;
      return false;
    }
    spdlog::warn(fmt, std::forward<Args>(args)...);
    if (suppressed_ > 0) spdlog::warn("  ({} similar messages suppressed)", suppressed_);
    suppressed_ = 0;
    last_ = now;
    logged_once_ = true;
    return true;
  }
  std::uint64_t total() const { return total_; }

 private:
  std::chrono::nanoseconds period_;
  std::chrono::steady_clock::time_point last_{};
  bool logged_once_ = false;
  std::uint64_t suppressed_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace omni::runtime

#endif
