#include "omni/runtime/data_path.hpp"

#include <filesystem>

namespace omni::runtime {

std::string data_path(std::string_view relative) {
  namespace fs = std::filesystem;
  const fs::path installed = fs::path(OMNI_INSTALL_DATADIR) / relative;
  if (fs::exists(installed)) return installed.string();
  return (fs::path(OMNI_SOURCE_DIR) / "deploy" / relative).string();
}

}  // namespace omni::runtime
