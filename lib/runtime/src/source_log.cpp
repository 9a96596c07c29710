#include "omni/runtime/source_log.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <utility>

namespace omni::runtime {

SourceLog::SourceLog(std::string writer, std::string topic, std::chrono::nanoseconds period)
    : writer_(std::move(writer)), topic_(std::move(topic)), refusals_(period) {}

std::string SourceLog::update(std::uint32_t followed, std::uint32_t refused) {
  std::string line;
  if (followed != followed_) {
    if (followed_ == 0) {
      line = fmt::format("{}: following the {} of source_id {}", topic_, writer_, followed);
      spdlog::info("{}", line);
    } else {
      // The takeover rule asks for the followed one's silence: a restart, not a second writer.
      line = fmt::format("{}: the {} of source_id {} took over from source_id {}, silent", topic_,
                         writer_, followed, followed_);
      spdlog::warn("{}", line);
    }
    followed_ = followed;
    named_.fill(0);  // the one followed before may come back as the other
  }
  if (refused == 0 || refused == followed || named(refused)) return line;
  constexpr const char* kRefused =
      "{}: another {} (source_id {}) beside the one followed (source_id {}): refused while the "
      "followed one writes, taken over only once it falls silent (a restart)";
  // Named only once its line is out: one the rate limit held back (a second controller just after
  // a restart's line) is tried again with its next sample, not left for ever unnamed.
  if (!refusals_.warn(kRefused, topic_, writer_, refused, followed)) return line;
  named_[next_] = refused;
  next_ = (next_ + 1) % named_.size();
  return fmt::format(kRefused, topic_, writer_, refused, followed);
}

bool SourceLog::named(std::uint32_t refused) const {
  for (const std::uint32_t id : named_) {
    if (id == refused) return true;
  }
  return false;
}

}  // namespace omni::runtime
