#pragma once

#include <vector>

#include <yaml-cpp/yaml.h>

#include "field_reader.hpp"
#include "omni/model/vehicle.hpp"

namespace omni::model::detail {

// Reads the `rotors:` list, filling each entry's missing shared fields from `rotor_defaults:`
// (an undefined node when the file has none), and checks the rotors against each other.
std::vector<RotorSpec> parse_rotors(const FieldReader& reader, const YAML::Node& rotor_defaults,
                                    const YAML::Node& rotors);

}  // namespace omni::model::detail
