// The top level of the vehicle file, and the checks that need more than one section.

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "body_parser.hpp"
#include "field_reader.hpp"
#include "omni/model/physical_constants.hpp"
#include "omni/model/vehicle.hpp"
#include "rotor_parser.hpp"
#include "yaml_document.hpp"

namespace omni::model {
namespace {

using detail::child_field;
using detail::FieldReader;
using detail::format_number;
using detail::Range;

// Names end up in health messages, logs and file names, so keep them plain.
constexpr std::size_t kMaxNameLength = 64;

std::string read_name(const FieldReader& reader, const YAML::Node& node) {
  const std::string name = reader.string(node, "name");
  const bool plain = std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return std::isalnum(c) != 0 || c == '_' || c == '-' || c == '.';
  });
  if (name.empty() || name.size() > kMaxNameLength || !plain) {
    reader.fail("name", "must be 1 to 64 characters of letters, digits, '_', '-' or '.', got \"" +
                            name + "\"");
  }
  return name;
}

Geofence read_geofence(const FieldReader& reader, const YAML::Node& node) {
  reader.expect_map(node, "geofence", {"min_ned_m", "max_ned_m"});
  Geofence fence;
  fence.min_ned_m =
      reader.vector3(reader.required(node, "min_ned_m", "geofence"), "geofence.min_ned_m");
  fence.max_ned_m =
      reader.vector3(reader.required(node, "max_ned_m", "geofence"), "geofence.max_ned_m");
  constexpr const char* kAxes[] = {"x", "y", "z"};
  for (Eigen::Index axis = 0; axis < 3; ++axis) {
    if (!(fence.min_ned_m[axis] < fence.max_ned_m[axis])) {
      reader.fail("geofence.max_ned_m", "must exceed min_ned_m on every axis, but on " +
                                            std::string(kAxes[axis]) + " max " +
                                            format_number(fence.max_ned_m[axis]) + " <= min " +
                                            format_number(fence.min_ned_m[axis]));
    }
  }
  return fence;
}

// The vehicle must be able to both climb and descend with level rotors.
void check_thrust_against_weight(const FieldReader& reader, const VehicleSpec& vehicle) {
  double total_max_n = 0.0;
  double total_min_n = 0.0;
  for (const RotorSpec& rotor : vehicle.rotors) {
    total_max_n += rotor.thrust_max_n;
    total_min_n += rotor.thrust_min_n;
  }
  const double weight_n = vehicle.mass_kg * kStandardGravity_m_s2;
  if (!(weight_n < total_max_n)) {
    reader.fail("mass_kg", "the weight " + format_number(weight_n) +
                               " N is not below the rotors' total thrust_max_n " +
                               format_number(total_max_n) + " N, so the vehicle cannot hover");
  }
  if (!(total_min_n < weight_n)) {
    reader.fail("mass_kg", "the rotors' total thrust_min_n " + format_number(total_min_n) +
                               " N is not below the weight " + format_number(weight_n) +
                               " N, so the vehicle cannot descend");
  }
}

void check_tilt_thrust_loss(const FieldReader& reader, const VehicleSpec& vehicle) {
  for (std::size_t i = 0; i < vehicle.rotors.size(); ++i) {
    const RotorSpec& rotor = vehicle.rotors[i];
    const double largest_tilt_rad = std::max(-rotor.tilt_min_rad, rotor.tilt_max_rad);
    if (vehicle.tilt_thrust_loss_per_rad * largest_tilt_rad >= 1.0) {
      reader.fail("tilt_thrust_loss_per_rad",
                  "would lose all thrust within the tilt range of rotors[" + std::to_string(i) +
                      "] (" + format_number(largest_tilt_rad) + " rad), got " +
                      format_number(vehicle.tilt_thrust_loss_per_rad));
    }
  }
}

VehicleSpec parse_document(const FieldReader& reader, const YAML::Node& root) {
  if (!root.IsMap()) {
    reader.fail("", "the top level must be a map of keys, got " + detail::describe_node(root));
  }
  reader.expect_map(
      root, "",
      {"name", "mass_kg", "inertia_kg_m2", "com_offset_frd_m", "drag_translational_n_s_per_m",
       "drag_rotational_n_m_s_per_rad", "thrust_curve_factor", "tilt_thrust_loss_per_rad",
       "geofence", "rotor_defaults", "rotors"});
  auto required = [&](const char* key) { return reader.required(root, key, ""); };
  auto optional = [&](const char* key) { return root[key]; };

  VehicleSpec vehicle;
  vehicle.name = read_name(reader, required("name"));
  vehicle.mass_kg = reader.number_in(required("mass_kg"), "mass_kg", Range::positive());
  vehicle.inertia_kg_m2 = detail::parse_inertia(reader, required("inertia_kg_m2"), "inertia_kg_m2");
  if (const YAML::Node node = optional("com_offset_frd_m"); node.IsDefined()) {
    vehicle.com_offset_frd_m = reader.vector3(node, "com_offset_frd_m");
  }
  if (const YAML::Node node = optional("drag_translational_n_s_per_m"); node.IsDefined()) {
    vehicle.drag_translational = detail::parse_drag(reader, node, "drag_translational_n_s_per_m");
  }
  if (const YAML::Node node = optional("drag_rotational_n_m_s_per_rad"); node.IsDefined()) {
    vehicle.drag_rotational = detail::parse_drag(reader, node, "drag_rotational_n_m_s_per_rad");
  }
  vehicle.thrust_curve_factor = reader.number_in(required("thrust_curve_factor"),
                                                 "thrust_curve_factor", Range::closed(0.0, 1.0));
  if (const YAML::Node node = optional("tilt_thrust_loss_per_rad"); node.IsDefined()) {
    vehicle.tilt_thrust_loss_per_rad =
        reader.number_in(node, "tilt_thrust_loss_per_rad", Range::closed(0.0, 1.0));
  }
  vehicle.geofence = read_geofence(reader, required("geofence"));
  vehicle.rotors = detail::parse_rotors(reader, optional("rotor_defaults"), required("rotors"));

  check_thrust_against_weight(reader, vehicle);
  check_tilt_thrust_loss(reader, vehicle);
  return vehicle;
}

}  // namespace

VehicleSpec parse_vehicle_yaml(const std::string& text, const std::string& origin_name_for_errors) {
  const FieldReader reader(origin_name_for_errors);
  const YAML::Node root = detail::load_single_document(reader, text, "a vehicle description");
  try {
    return parse_document(reader, root);
  } catch (const YAML::Exception& error) {
    // The checks above should leave nothing for yaml-cpp to reject; this keeps the promise
    // that every failure names the file.
    reader.fail("", std::string("unexpected YAML error: ") + error.what());
  }
}

VehicleSpec load_vehicle_file(const std::filesystem::path& path) {
  const std::string origin = path.string();
  std::error_code status_error;
  const std::filesystem::file_status status = std::filesystem::status(path, status_error);
  if (status.type() == std::filesystem::file_type::not_found) {
    throw VehicleFileError(origin, "", "no such vehicle file");
  }
  if (status_error) {
    throw VehicleFileError(origin, "", "cannot read the vehicle file: " + status_error.message());
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw VehicleFileError(origin, "", "is not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw VehicleFileError(origin, "",
                           std::string("cannot open the vehicle file: ") + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw VehicleFileError(origin, "", "reading the vehicle file failed");
  return parse_vehicle_yaml(text.str(), origin);
}

}  // namespace omni::model
