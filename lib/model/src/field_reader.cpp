#include "field_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <vector>

#include "omni/model/vehicle_file_error.hpp"

namespace omni::model::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string unknown_key_reason(const std::string& key,
                               const std::vector<std::string_view>& allowed) {
  const std::string wanted = lowercase(key);
  // A key without its unit suffix ("mass" for "mass_kg") is the commonest slip.
  if (wanted.size() >= 3) {
    for (const std::string_view candidate : allowed) {
      const std::string known = lowercase(candidate);
      if (known.starts_with(wanted) || wanted.starts_with(known)) {
        return "unknown key, did you mean '" + std::string(candidate) + "'?";
      }
    }
  }
  std::string_view best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string_view candidate : allowed) {
    const std::size_t distance = edit_distance(wanted, lowercase(candidate));
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  // Beyond a third of the key's length a "suggestion" is noise, so list the choices instead.
  if (!best.empty() && best_distance * 3 <= std::max<std::size_t>(key.size(), 3)) {
    return "unknown key, did you mean '" + std::string(best) + "'?";
  }
  std::string reason = "unknown key, expected one of:";
  for (const std::string_view candidate : allowed) {
    reason += ' ';
    reason += candidate;
  }
  return reason;
}

bool is_integer_text(const std::string& text) {
  std::size_t start = (!text.empty() && (text[0] == '+' || text[0] == '-')) ? 1 : 0;
  if (start == text.size()) return false;
  return std::all_of(text.begin() + static_cast<std::ptrdiff_t>(start), text.end(),
                     [](unsigned char c) { return std::isdigit(c) != 0; });
}

}  // namespace

std::string child_field(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string element_field(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

std::string format_number(double value) {
  std::ostringstream out;
  out << std::setprecision(10) << value;
  return out.str();
}

// yaml-cpp tags a quoted scalar "!"; an explicit !!str gives the long form.
bool is_quoted_string(const YAML::Node& node) {
  return node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str";
}

std::optional<double> plain_number(const YAML::Node& node) {
  double value = 0.0;
  if (!node.IsScalar() || is_quoted_string(node) || !YAML::convert<double>::decode(node, value)) {
    return std::nullopt;
  }
  return value;
}

std::optional<long long> plain_integer(const YAML::Node& node) {
  if (!node.IsScalar() || is_quoted_string(node) || !is_integer_text(node.Scalar())) {
    return std::nullopt;
  }
  try {
    return std::stoll(node.Scalar());
  } catch (const std::out_of_range&) {
    return std::nullopt;
  }
}

std::string format_vector(const Eigen::Vector3d& value) {
  std::string out = "[";
  out += format_number(value.x());
  out += ", ";
  out += format_number(value.y());
  out += ", ";
  out += format_number(value.z());
  out += ']';
  return out;
}

std::string lowercase(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

Range Range::positive() {
  return {0.0, kInf, true, true};
}
Range Range::non_negative() {
  return {0.0, kInf, false, true};
}
Range Range::closed(double lo, double hi) {
  return {lo, hi, false, false};
}
Range Range::open_closed(double lo, double hi) {
  return {lo, hi, true, false};
}

bool Range::contains(double value) const {
  const bool above_lo = lo_open ? value > lo : value >= lo;
  const bool below_hi = hi_open ? value < hi : value <= hi;
  return above_lo && below_hi;
}

std::string Range::describe() const {
  if (hi == kInf) return std::string(lo_open ? "> " : ">= ") + format_number(lo);
  if (lo == -kInf) return std::string(hi_open ? "< " : "<= ") + format_number(hi);
  return std::string("within ") + (lo_open ? "(" : "[") + format_number(lo) + ", " +
         format_number(hi) + (hi_open ? ")" : "]");
}

std::string describe_node(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size()) + " items";
  if (node.IsMap()) return "a map";
  std::string text = node.Scalar();
  constexpr std::size_t kMaxShown = 40;
  if (text.size() > kMaxShown) text = text.substr(0, kMaxShown) + "...";
  return is_quoted_string(node) ? "the string \"" + text + "\"" : text;
}

void FieldReader::fail(const std::string& field, const std::string& reason) const {
  throw VehicleFileError(origin_, field, reason);
}

void FieldReader::expect_map(const YAML::Node& node, const std::string& field,
                             const std::vector<std::string_view>& allowed) const {
  if (!node.IsMap()) fail(field, "must be a map of keys, got " + describe_node(node));
  std::vector<std::string> seen;
  for (const auto& entry : node) {
    if (!entry.first.IsScalar()) {
      fail(field, "keys must be plain names, got " + describe_node(entry.first));
    }
    const std::string& key = entry.first.Scalar();
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      fail(child_field(field, key), "duplicate key");
    }
    seen.push_back(key);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      fail(child_field(field, key), unknown_key_reason(key, allowed));
    }
  }
}

void FieldReader::expect_sequence(const YAML::Node& node, const std::string& field) const {
  if (!node.IsSequence()) fail(field, "must be a list, got " + describe_node(node));
}

YAML::Node FieldReader::required(const YAML::Node& map, std::string_view key,
                                 const std::string& parent) const {
  const YAML::Node node = map[std::string(key)];
  if (!node.IsDefined()) fail(child_field(parent, key), "required key is missing");
  return node;
}

double FieldReader::number(const YAML::Node& node, const std::string& field) const {
  const std::optional<double> value = plain_number(node);
  if (!value) fail(field, "must be a number, got " + describe_node(node));
  if (!std::isfinite(*value)) fail(field, "must be a finite number, got " + node.Scalar());
  return *value;
}

double FieldReader::number_in(const YAML::Node& node, const std::string& field,
                              const Range& range) const {
  const double value = number(node, field);
  if (!range.contains(value)) {
    fail(field, "must be " + range.describe() + ", got " + format_number(value));
  }
  return value;
}

long long FieldReader::integer(const YAML::Node& node, const std::string& field) const {
  const std::optional<long long> value = plain_integer(node);
  if (value) return *value;
  if (node.IsScalar() && !is_quoted_string(node) && is_integer_text(node.Scalar())) {
    fail(field, "integer out of range, got " + node.Scalar());
  }
  fail(field, "must be an integer, got " + describe_node(node));
}

long long FieldReader::integer_in(const YAML::Node& node, const std::string& field, long long lo,
                                  long long hi) const {
  const long long value = integer(node, field);
  if (value < lo || value > hi) {
    fail(field, "must be within [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                    std::to_string(value));
  }
  return value;
}

std::string FieldReader::string(const YAML::Node& node, const std::string& field) const {
  if (!node.IsScalar()) fail(field, "must be a string, got " + describe_node(node));
  return node.Scalar();
}

bool FieldReader::boolean(const YAML::Node& node, const std::string& field) const {
  if (node.IsScalar() && !is_quoted_string(node)) {
    const std::string text = lowercase(node.Scalar());
    if (text == "true") return true;
    if (text == "false") return false;
  }
  fail(field, "must be true or false, got " + describe_node(node));
}

Eigen::Vector3d FieldReader::vector3(const YAML::Node& node, const std::string& field) const {
  if (!node.IsSequence() || node.size() != 3) {
    fail(field, "must be a list of 3 numbers [x, y, z], got " + describe_node(node));
  }
  Eigen::Vector3d out;
  for (std::size_t i = 0; i < 3; ++i) {
    out[static_cast<Eigen::Index>(i)] = number(node[i], element_field(field, i));
  }
  return out;
}

Eigen::Matrix3d FieldReader::matrix3_rows(const YAML::Node& node, const std::string& field) const {
  if (!node.IsSequence() || node.size() != 3) {
    fail(field, "must be a list of 3 rows of 3 numbers, got " + describe_node(node));
  }
  Eigen::Matrix3d out;
  for (std::size_t i = 0; i < 3; ++i) {
    out.row(static_cast<Eigen::Index>(i)) = vector3(node[i], element_field(field, i)).transpose();
  }
  return out;
}

}  // namespace omni::model::detail
