#ifndef OMNI_LAUNCH_BINARY_SEARCH_HPP
#define OMNI_LAUNCH_BINARY_SEARCH_HPP

#include <string>
#include <vector>

namespace omni::launch {

// Where a graph's bare binary names are looked for, first match wins:
// --bin-dir entries, then OMNI_BIN_PATH (':'-separated), then the directory
// omni-launch itself is in (an installed prefix keeps them together), then
// the build tree omni-launch was built in, then PATH.
std::vector<std::string> search_dirs(const std::vector<std::string>& bin_dirs);

// A path (containing '/') is taken as it is; a bare name is searched. Throws
// std::runtime_error naming the binary and the directories tried.
std::string resolve_binary(const std::string& binary, const std::vector<std::string>& dirs);

}  // namespace omni::launch

#endif
