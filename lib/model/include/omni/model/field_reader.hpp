#pragma once

// Typed access to YAML nodes that turns every problem into a VehicleFileError naming the file
// and the field, so each parser stays a list of "read this key as that". Every config file
// (vehicle, scenario, ...) uses it, so all of them report "<file>: <field>: <reason>".

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

namespace omni::model::detail {

// "parent.key", or "key" at the top level.
std::string child_field(const std::string& parent, std::string_view key);
// "parent[index]".
std::string element_field(const std::string& parent, std::size_t index);
// Up to 10 significant digits, no trailing zeros: values read back as written in the file.
std::string format_number(double value);
std::string format_vector(const Eigen::Vector3d& value);  // "[x, y, z]"
std::string lowercase(std::string_view text);
// A quoted or !!str scalar: YAML says it is text, even when it looks like a number.
bool is_quoted_string(const YAML::Node& node);
// The number a plain scalar holds, or nothing. yaml-cpp's own as<double>() also reads a quoted
// "1.5", which YAML says is text; every config file reads its numbers here so that none takes it.
std::optional<double> plain_number(const YAML::Node& node);
// The integer a plain scalar holds, or nothing (other text, or past 64 bits).
std::optional<long long> plain_integer(const YAML::Node& node);

// An interval of accepted values; either end may be open or infinite.
struct Range {
  double lo;
  double hi;
  bool lo_open;
  bool hi_open;

  static Range positive();                         // (0, inf)
  static Range non_negative();                     // [0, inf)
  static Range closed(double lo, double hi);       // [lo, hi]
  static Range open_closed(double lo, double hi);  // (lo, hi]

  bool contains(double value) const;
  std::string describe() const;  // "> 0", ">= 0", "within [0, 90]", "within (0, 1]"
};

class FieldReader {
 public:
  explicit FieldReader(std::string origin) : origin_(std::move(origin)) {}

  const std::string& origin() const { return origin_; }

  [[noreturn]] void fail(const std::string& field, const std::string& reason) const;

  // Requires a map whose keys are all in `allowed`, each once. An unknown key is named with
  // the closest allowed key as a hint, because typos are what this check exists for.
  void expect_map(const YAML::Node& node, const std::string& field,
                  const std::vector<std::string_view>& allowed) const;
  void expect_sequence(const YAML::Node& node, const std::string& field) const;
  // The node of a key that must be present.
  YAML::Node required(const YAML::Node& map, std::string_view key, const std::string& parent) const;

  // A plain (unquoted) scalar that parses as a finite number.
  double number(const YAML::Node& node, const std::string& field) const;
  double number_in(const YAML::Node& node, const std::string& field, const Range& range) const;
  // A plain scalar that parses as an integer.
  long long integer(const YAML::Node& node, const std::string& field) const;
  long long integer_in(const YAML::Node& node, const std::string& field, long long lo,
                       long long hi) const;
  std::string string(const YAML::Node& node, const std::string& field) const;
  // A plain true or false (yes/no/on/off are refused: they read as strings elsewhere).
  bool boolean(const YAML::Node& node, const std::string& field) const;
  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& field) const;
  // A list of three rows of three numbers.
  Eigen::Matrix3d matrix3_rows(const YAML::Node& node, const std::string& field) const;

 private:
  std::string origin_;
};

// What a node holds, as the "got ..." part of a message: 120, the string "13", a list.
std::string describe_node(const YAML::Node& node);

}  // namespace omni::model::detail
