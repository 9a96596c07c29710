#ifndef OMNI_RUNTIME_SOURCE_LOG_HPP
#define OMNI_RUNTIME_SOURCE_LOG_HPP

#include <array>
#include <chrono>
#include <cstddef>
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
  // `writer` names what writes the stream ("controller"), `topic` the stream; the refusals' lines
  // come at most once a `period`.
  SourceLog(std::string writer, std::string topic,
            std::chrono::nanoseconds period = std::chrono::seconds(1));

  // After each sample, with what the follower says now. Returns what it logged ("" when nothing
  // changed): the first source, each takeover, and each other source refused that it has not named
  // since the last takeover (rate-limited, and one held back is named once the limit allows): a
  // restarted writer's first samples, refused until its takeover, as a second writer's are. Nothing
  // is formatted unless it is logged: this runs once a sample, and two other writers alternate
  // their refused samples.
  std::string update(std::uint32_t followed, std::uint32_t refused);

 private:
  bool named(std::uint32_t refused) const;

  std::string writer_;
  std::string topic_;
  std::uint32_t followed_ = 0;
  // The other sources named since the last takeover, the oldest overwritten first.
  std::array<std::uint32_t, 8> named_{};
  std::size_t next_ = 0;
  RateLimitedLog refusals_;
};

}  // namespace omni::runtime

#endif  // OMNI_RUNTIME_SOURCE_LOG_HPP
