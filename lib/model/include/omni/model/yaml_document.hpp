#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "omni/model/field_reader.hpp"

namespace omni::model::detail {

// Parses `text` as exactly one YAML document that is not empty, or fails with a whole-file
// error (field "") giving the line of a syntax error.
YAML::Node load_single_document(const FieldReader& reader, const std::string& text);

}  // namespace omni::model::detail
