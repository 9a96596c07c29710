#pragma once

// Mass properties and drag: the parts of the vehicle file that are 3x3 matrices.

#include <string>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "field_reader.hpp"

namespace omni::model::detail {

// {xx, yy, zz[, xy, xz, yz]} or three rows; symmetric, positive definite and physically
// realisable (principal moments obey the triangle inequality).
Eigen::Matrix3d parse_inertia(const FieldReader& reader, const YAML::Node& node,
                              const std::string& field);

// Three numbers (the diagonal) or three rows; it must not feed energy in, so the symmetric
// part has to be positive semi-definite.
Eigen::Matrix3d parse_drag(const FieldReader& reader, const YAML::Node& node,
                           const std::string& field);

}  // namespace omni::model::detail
