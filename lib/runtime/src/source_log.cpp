#include "omni/runtime/source_log.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <utility>

namespace omni::runtime {

SourceLog::SourceLog(std::string writer, std::string topic)
    : writer_(std::move(writer)), topic_(std::move(topic)) {}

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
  }
  if (refused != refused_ && refused != 0 && refused != followed) {
    refused_ = refused;
    line = fmt::format(
        "{}: another {} (source_id {}) beside the one followed (source_id {}): refused while the "
        "followed one writes, taken over only once it falls silent (a restart)",
        topic_, writer_, refused, followed);
    refusals_.warn("{}", line);
  }
  return line;
}

}  // namespace omni::runtime
