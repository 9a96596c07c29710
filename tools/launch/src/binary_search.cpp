#include "omni/launch/binary_search.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace omni::launch {

namespace {

void append_path_list(const char* list, std::vector<std::string>& out) {
  if (list == nullptr) return;
  std::stringstream in(list);
  std::string dir;
  while (std::getline(in, dir, ':')) {
    if (!dir.empty()) out.push_back(dir);
  }
}

bool executable(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

std::vector<std::string> search_dirs(const std::vector<std::string>& bin_dirs) {
  std::vector<std::string> dirs = bin_dirs;
  append_path_list(std::getenv("OMNI_BIN_PATH"), dirs);
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(self.parent_path().string());
  append_path_list(OMNI_LAUNCH_BUILD_BIN_DIRS, dirs);
  append_path_list(std::getenv("PATH"), dirs);
  return dirs;
}

std::string resolve_binary(const std::string& binary, const std::vector<std::string>& dirs) {
  if (binary.find('/') != std::string::npos) {
    if (!executable(binary)) throw std::runtime_error(binary + ": not an executable file");
    return std::filesystem::absolute(binary).string();
  }
  for (const auto& d : dirs) {
    const auto candidate = std::filesystem::path(d) / binary;
    if (executable(candidate)) return std::filesystem::absolute(candidate).string();
  }
  std::string tried;
  for (const auto& d : dirs) tried += (tried.empty() ? "" : ":") + d;
  throw std::runtime_error(binary + ": not found in " + tried +
                           " (give --bin-dir or OMNI_BIN_PATH)");
}

std::vector<ServiceBinary> find_service_binaries(const GraphSpec& graph,
                                                 const std::vector<std::string>& dirs) {
  std::vector<ServiceBinary> out(graph.services.size());
  for (std::size_t i = 0; i < graph.services.size(); ++i) {
    const ServiceSpec& spec = graph.services[i];
    try {
      out[i].path = resolve_binary(spec.binary, dirs);
    } catch (const std::runtime_error& e) {
      out[i].error = e.what();
    }
  }
  return out;
}

std::vector<std::string> require_service_binaries(const GraphSpec& graph,
                                                  const std::vector<std::string>& dirs) {
  std::vector<std::string> paths;
  std::string missing;
  auto binaries = find_service_binaries(graph, dirs);
  for (std::size_t i = 0; i < binaries.size(); ++i) {
    if (!binaries[i].found()) {
      if (!missing.empty()) missing += '\n';
      missing += "service ";
      missing += graph.services[i].name + ": " + binaries[i].error;
    }
    paths.push_back(std::move(binaries[i].path));
  }
  if (!missing.empty()) throw std::runtime_error(missing);
  return paths;
}

}  // namespace omni::launch
