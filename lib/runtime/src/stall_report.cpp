#include "omni/runtime/stall_report.hpp"

#include <fmt/format.h>

#include <utility>

namespace omni::runtime {

StallReport::StallReport(std::string who, std::string excused_by)
    : who_(std::move(who)), excused_by_(std::move(excused_by)) {}

void StallReport::update(std::uint64_t stalls, std::uint64_t stalled_ns) {
  stalled_ns_ = stalled_ns;
  if (stalls == stalls_) return;
  stalls_ = stalls;
  // The watchdog grants at most one limit of it between two commands, so "up to".
  log_.warn(
      "{} stood still: {} stalls, {:.1f} ms in all; up to one limit of it between two "
      "commands is not held against {}",
      who_, stalls_, static_cast<double>(stalled_ns_) * 1e-6, excused_by_);
}

std::string StallReport::detail() const {
  if (stalls_ == 0) return {};
  return fmt::format(" stalled {:.0f} ms", static_cast<double>(stalled_ns_) * 1e-6);
}

}  // namespace omni::runtime
