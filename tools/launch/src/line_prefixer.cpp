#include "omni/launch/line_prefixer.hpp"

namespace omni::launch {

LinePrefixer::LinePrefixer(std::string name, std::size_t max_line)
    : prefix_("[" + std::move(name) + "] "), max_line_(max_line) {}

std::string LinePrefixer::feed(std::string_view chunk) {
  std::string out;
  for (const char c : chunk) {
    if (c == '\n') {
      out += prefix_ + partial_ + '\n';
      partial_.clear();
      continue;
    }
    partial_ += c;
    if (partial_.size() >= max_line_) {
      out += prefix_ + partial_ + '\n';
      partial_.clear();
    }
  }
  return out;
}

std::string LinePrefixer::flush() {
  if (partial_.empty()) return {};
  std::string out = prefix_ + partial_ + '\n';
  partial_.clear();
  return out;
}

}  // namespace omni::launch
