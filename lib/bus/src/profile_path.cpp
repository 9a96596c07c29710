#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "participant.hpp"

namespace omni::bus::detail {

std::string default_profile_path(const NodeOptions& options, const char* file_name) {
  const std::string name(file_name);
  const char* vendor_var =
      name.rfind("fastdds", 0) == 0 ? "FASTRTPS_DEFAULT_PROFILES_FILE" : "CYCLONEDDS_URI";
  if (const char* v = std::getenv(vendor_var); v != nullptr && *v != '\0') return "";

  namespace fs = std::filesystem;
  std::string dir = options.profile_dir;
  if (dir.empty()) {
    if (const char* v = std::getenv("OMNI_DDS_PROFILE_DIR"); v != nullptr && *v != '\0') dir = v;
  }
  if (dir.empty()) {
    // An installed tree wins over the source tree the binary was built from.
    dir = fs::exists(fs::path(OMNI_DDS_PROFILE_INSTALL_DIR) / name) ? OMNI_DDS_PROFILE_INSTALL_DIR
                                                                    : OMNI_DDS_PROFILE_SOURCE_DIR;
  }
  const fs::path path = fs::path(dir) / name;
  if (!fs::exists(path)) {
    throw std::runtime_error("DDS profile " + path.string() +
                             " not found (set OMNI_DDS_PROFILE_DIR or " + vendor_var + ")");
  }
  return path.string();
}

}  // namespace omni::bus::detail
