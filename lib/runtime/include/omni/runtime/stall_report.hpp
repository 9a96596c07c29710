#ifndef OMNI_RUNTIME_STALL_REPORT_HPP
#define OMNI_RUNTIME_STALL_REPORT_HPP

#include <cstdint>
#include <string>

#include "omni/runtime/logging.hpp"

namespace omni::runtime {

// What a HAL says when its own process stood still and its command watchdog excused the
// stretch: a watchdog trip after a dead graph comes that much later, so each new stall is
// logged (at a limited rate) and the total stays in the health detail.
class StallReport {
 public:
  // `who` stood still; `excused_by` names the rule, e.g. "the pipeline by the command watchdog".
  StallReport(std::string who, std::string excused_by);

  // The stall counter and total so far; warns when the counter moved.
  void update(std::uint64_t stalls, std::uint64_t stalled_ns);
  // "" before any stall, else " stalled N ms", to append to a health detail.
  std::string detail() const;
  std::uint64_t warnings() const { return log_.total(); }

 private:
  std::string who_;
  std::string excused_by_;
  std::uint64_t stalls_ = 0;
  std::uint64_t stalled_ns_ = 0;
  RateLimitedLog log_;
};

}  // namespace omni::runtime

#endif  // OMNI_RUNTIME_STALL_REPORT_HPP
