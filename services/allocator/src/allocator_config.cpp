#include "omni/allocator/allocator_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "omni/allocator/allocator_registry.hpp"
#include "omni/model/field_reader.hpp"

namespace omni::allocator {

namespace {
[[noreturn]] void fail(const std::string& origin, const std::string& field,
                       const std::string& why) {
  throw std::runtime_error(origin + ": " + field + ": " + why);
}
}  // namespace

PipelineOptions parse_allocator_config(const std::string& yaml_text, const std::string& origin,
                                       PipelineOptions options) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    fail(origin, "(file)", std::string("not valid YAML: ") + e.what());
  }
  // An empty file is more often a truncated or wrong one than a wish for the defaults.
  if (root.IsNull())
    fail(origin, "(file)", "is empty (no settings): write {} to take every default");
  if (!root.IsMap()) fail(origin, "(file)", "expected a map of keys");
  std::set<std::string> seen;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (!seen.insert(key).second) fail(origin, key, "duplicate key");
    const YAML::Node& value = kv.second;
    if (key == "allocator") {
      if (!value.IsScalar()) fail(origin, key, "expected an allocator name");
      const std::string name = value.as<std::string>();
      if (std::find(kAllocatorNames.begin(), kAllocatorNames.end(), name) ==
          kAllocatorNames.end()) {
        fail(origin, key, "unknown allocator '" + name + "'; known: " + known_allocators());
      }
      options.allocator = name;
    } else if (key == "blend_window_s") {
      const std::optional<double> s = model::detail::plain_number(value);
      if (!s) fail(origin, key, "expected a number of seconds");
      if (!(*s >= 0.0 && *s <= 1.0)) fail(origin, key, "must be within [0, 1] s");
      options.blend_window_s = *s;
    } else {
      fail(origin, key, "unknown key (known: allocator, blend_window_s)");
    }
  }
  return options;
}

PipelineOptions load_allocator_config(const std::filesystem::path& path, PipelineOptions base) {
  std::ifstream in(path);
  if (!in) fail(path.string(), "(file)", "cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return parse_allocator_config(text.str(), path.string(), base);
}

}  // namespace omni::allocator
