#ifndef OMNI_LAUNCH_LINE_PREFIXER_HPP
#define OMNI_LAUNCH_LINE_PREFIXER_HPP

#include <cstddef>
#include <string>
#include <string_view>

namespace omni::launch {

// Cuts a child's output stream into lines and puts its name before each, so
// the graph's logs interleave by whole lines. A line that never ends is cut
// at `max_line` so one process cannot hold the buffer.
class LinePrefixer {
 public:
  explicit LinePrefixer(std::string name, std::size_t max_line = 16384);
  // The complete lines in `chunk` (with what was held back), prefixed.
  std::string feed(std::string_view chunk);
  // What is left of an unterminated last line, as a line; for EOF.
  std::string flush();

 private:
  std::string prefix_;
  std::size_t max_line_;
  std::string partial_;
};

}  // namespace omni::launch

#endif
