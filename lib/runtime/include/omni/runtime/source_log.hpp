#ifndef OMNI_RUNTIME_SOURCE_LOG_HPP
#define OMNI_RUNTIME_SOURCE_LOG_HPP

#include <cstdint>
#include <string>

#include "omni/runtime/logging.hpp"

namespace omni::runtime {

// Says which writer of a stream a second writer may share a service follows (msg::SourceFollower):
// the first, a takeover (a writer restarted after the followed one fell silent) and a second one
// refused beside it. A second controller or estimator started by mistake is otherwise seen only as
// a count of refused inputs, under the followed stream's own rejections.
class SourceLog {
 public:
  // `writer` names what writes the stream ("controller"), `topic` the stream.
  SourceLog(std::string writer, std::string topic);

  // After each sample, with what the follower says now. Returns what it logged ("" when nothing
  // changed): the first source, each takeover, and each new other source refused (rate-limited):
  // a restarted writer's first samples, refused until its takeover, as a second writer's are.
  std::string update(std::uint32_t followed, std::uint32_t refused);

 private:
  std::string writer_;
  std::string topic_;
  std::uint32_t followed_ = 0;
  std::uint32_t refused_ = 0;
  RateLimitedLog refusals_;
};

}  // namespace omni::runtime

#endif  // OMNI_RUNTIME_SOURCE_LOG_HPP
