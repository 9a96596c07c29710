#pragma once

#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include "omni/model/field_reader.hpp"

namespace omni::model::detail {

// Parses `text` as exactly one YAML document that is not empty, or fails with a whole-file
// error (field "") giving the line of a syntax error. `expected` says what the file should
// hold, for the error about an empty one.
YAML::Node load_single_document(const FieldReader& reader, const std::string& text,
                                std::string_view expected);

}  // namespace omni::model::detail
