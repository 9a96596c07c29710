#include "rotor_parser.hpp"

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <string_view>

namespace omni::model::detail {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
// Closer than this, two rotors are the same rotor listed twice.
constexpr double kMinRotorSpacing_m = 1e-3;
// Below this the rotor sits on the body z axis and has no arm direction.
constexpr double kMinArmLength_m = 1e-6;

// Where a key may appear. Outputs and geometry differ per rotor by nature, so a default for
// them would be a mistake waiting to happen.
enum class Placement { kDefaultsOrRotor, kRotorOnly };
enum class Presence { kRequired, kOptional };

using ReadFn = void (*)(const FieldReader&, const YAML::Node&, const std::string&, RotorSpec&);

struct RotorField {
  std::string_view key;
  Placement placement;
  Presence presence;
  ReadFn read;
};

int read_spin(const FieldReader& reader, const YAML::Node& node, const std::string& field) {
  if (node.IsScalar()) {
    const std::string text = lowercase(node.Scalar());
    if (text == "ccw") return 1;
    if (text == "cw") return -1;
    if (!is_quoted_string(node) && (text == "+1" || text == "1")) return 1;
    if (!is_quoted_string(node) && text == "-1") return -1;
  }
  reader.fail(field, "must be ccw (+1) or cw (-1), got " + describe_node(node));
}

int read_sign(const FieldReader& reader, const YAML::Node& node, const std::string& field) {
  const long long value = reader.integer(node, field);
  if (value != 1 && value != -1) reader.fail(field, "must be +1 or -1, got " + node.Scalar());
  return static_cast<int>(value);
}

Eigen::Vector3d read_tilt_axis(const FieldReader& reader, const YAML::Node& node,
                               const std::string& field) {
  const Eigen::Vector3d given = reader.vector3(node, field);
  const double norm = given.norm();
  if (!(norm > 1e-9)) reader.fail(field, "must be a nonzero vector, got " + format_vector(given));
  Eigen::Vector3d axis = given / norm;
  // The model keeps the neutral thrust along -z and tilts it about a horizontal arm.
  if (std::abs(axis.z()) > 1e-6) {
    reader.fail(field, "must lie in the body x-y plane (z = 0), got " + format_vector(given));
  }
  axis.z() = 0.0;
  return axis.normalized();
}

// Validation order and the key list shown for an unknown key follow this table.
constexpr std::array<RotorField, 17> kRotorFields{{
    {"position_frd_m", Placement::kRotorOnly, Presence::kRequired,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.position_frd_m = r.vector3(n, f);
     }},
    {"tilt_axis_frd", Placement::kRotorOnly, Presence::kOptional,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.tilt_axis_frd = read_tilt_axis(r, n, f);
     }},
    {"spin", Placement::kRotorOnly, Presence::kRequired,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.spin = read_spin(r, n, f);
     }},
    {"motor_output", Placement::kRotorOnly, Presence::kRequired,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.motor_output = static_cast<int>(r.integer_in(n, f, 0, kPx4MotorOutputs - 1));
     }},
    {"servo_output", Placement::kRotorOnly, Presence::kRequired,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.servo_output = static_cast<int>(r.integer_in(n, f, 0, kPx4ServoOutputs - 1));
     }},
    {"k_T_n_per_rad2_s2", Placement::kDefaultsOrRotor, Presence::kRequired,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.k_T_n_per_rad2_s2 = r.number_in(n, f, Range::positive());
     }},
    // Real ratios are a few centimetres; the bound catches k_Q given in place of k_Q/k_T's unit.
    {"k_Q_over_k_T_m", Placement::kDefaultsOrRotor, Presence::kRequired,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.k_Q_over_k_T_m = r.number_in(n, f, Range::open_closed(0.0, 1.0));
     }},
    {"thrust_max_n", Placement::kDefaultsOrRotor, Presence::kRequired,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.thrust_max_n = r.number_in(n, f, Range::positive());
     }},
    {"thrust_min_n", Placement::kDefaultsOrRotor, Presence::kRequired,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.thrust_min_n = r.number_in(n, f, Range::non_negative());
     }},
    {"tilt_min_deg", Placement::kDefaultsOrRotor, Presence::kRequired,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.tilt_min_rad = r.number_in(n, f, Range::closed(-90.0, 0.0)) * kRadPerDeg;
     }},
    {"tilt_max_deg", Placement::kDefaultsOrRotor, Presence::kRequired,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.tilt_max_rad = r.number_in(n, f, Range::closed(0.0, 90.0)) * kRadPerDeg;
     }},
    // Upper bounds of 1 s catch milliseconds written as seconds.
    {"motor_tau_up_s", Placement::kDefaultsOrRotor, Presence::kRequired,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.motor_tau_up_s = r.number_in(n, f, Range::open_closed(0.0, 1.0));
     }},
    {"motor_tau_down_s", Placement::kDefaultsOrRotor, Presence::kRequired,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.motor_tau_down_s = r.number_in(n, f, Range::open_closed(0.0, 1.0));
     }},
    {"servo_rate_max_rad_s", Placement::kDefaultsOrRotor, Presence::kRequired,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.servo_rate_max_rad_s = r.number_in(n, f, Range::positive());
     }},
    {"servo_tau_s", Placement::kDefaultsOrRotor, Presence::kOptional,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.servo_tau_s = r.number_in(n, f, Range::closed(0.0, 1.0));
     }},
    // A trim beyond 20 degrees means the gimbal is assembled wrong, not that it needs trimming.
    {"servo_trim_deg", Placement::kDefaultsOrRotor, Presence::kOptional,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.servo_trim_rad = r.number_in(n, f, Range::closed(-20.0, 20.0)) * kRadPerDeg;
     }},
    {"servo_direction", Placement::kDefaultsOrRotor, Presence::kOptional,
     [](const FieldReader& r, const YAML::Node& n, const std::string& f, RotorSpec& s) {
       s.servo_direction = read_sign(r, n, f);
     }},
}};

const std::vector<std::string_view>& rotor_keys() {
  static const std::vector<std::string_view> keys = [] {
    std::vector<std::string_view> out;
    for (const RotorField& field : kRotorFields) out.push_back(field.key);
    return out;
  }();
  return keys;
}

bool from_rotor_entry(const std::string& field) {
  return field.starts_with("rotors[");
}

// Blames the bound the rotor entry overrides, since a shared default is less likely wrong.
void require_less(const FieldReader& reader, double lo, std::string_view lo_key,
                  const std::string& lo_field, double hi, std::string_view hi_key,
                  const std::string& hi_field) {
  if (lo < hi) return;
  if (from_rotor_entry(hi_field) && !from_rotor_entry(lo_field)) {
    reader.fail(hi_field, "must be greater than " + std::string(lo_key) + " (" + format_number(lo) +
                              "), got " + format_number(hi));
  }
  reader.fail(lo_field, "must be less than " + std::string(hi_key) + " (" + format_number(hi) +
                            "), got " + format_number(lo));
}

void check_rotor_defaults(const FieldReader& reader, const YAML::Node& defaults) {
  reader.expect_map(defaults, "rotor_defaults", rotor_keys());
  RotorSpec scratch;
  for (const RotorField& field : kRotorFields) {
    const YAML::Node node = defaults[std::string(field.key)];
    if (!node.IsDefined()) continue;
    const std::string path = child_field("rotor_defaults", field.key);
    if (field.placement == Placement::kRotorOnly) {
      reader.fail(path, "differs per rotor: give it in each rotors entry");
    }
    field.read(reader, node, path, scratch);
  }
}

RotorSpec read_rotor(const FieldReader& reader, const YAML::Node& defaults, const YAML::Node& entry,
                     const std::string& entry_field) {
  reader.expect_map(entry, entry_field, rotor_keys());
  RotorSpec rotor;
  std::map<std::string_view, std::string> origin;  // key -> the field its value came from
  const YAML::Node no_default(YAML::NodeType::Undefined);
  for (const RotorField& field : kRotorFields) {
    const YAML::Node own = entry[std::string(field.key)];
    const bool may_default = field.placement == Placement::kDefaultsOrRotor && defaults.IsMap();
    const YAML::Node shared = may_default ? defaults[std::string(field.key)] : no_default;
    const std::string own_field = child_field(entry_field, field.key);
    if (!own.IsDefined() && !shared.IsDefined()) {
      if (field.presence == Presence::kOptional) continue;
      reader.fail(own_field, field.placement == Placement::kDefaultsOrRotor
                                 ? "required key is missing (give it here or in rotor_defaults)"
                                 : "required key is missing");
    }
    const std::string path = own.IsDefined() ? own_field : child_field("rotor_defaults", field.key);
    field.read(reader, own.IsDefined() ? own : shared, path, rotor);
    origin[field.key] = path;
  }

  if (!origin.contains("tilt_axis_frd")) {
    const Eigen::Vector3d arm(rotor.position_frd_m.x(), rotor.position_frd_m.y(), 0.0);
    if (arm.norm() < kMinArmLength_m) {
      reader.fail(child_field(entry_field, "tilt_axis_frd"),
                  "required for a rotor on the body z axis, which has no arm direction");
    }
    rotor.tilt_axis_frd = arm.normalized();
  }
  require_less(reader, rotor.thrust_min_n, "thrust_min_n", origin["thrust_min_n"],
               rotor.thrust_max_n, "thrust_max_n", origin["thrust_max_n"]);
  require_less(reader, rotor.tilt_min_rad * kDegPerRad, "tilt_min_deg", origin["tilt_min_deg"],
               rotor.tilt_max_rad * kDegPerRad, "tilt_max_deg", origin["tilt_max_deg"]);
  return rotor;
}

void check_rotors_against_each_other(const FieldReader& reader,
                                     const std::vector<RotorSpec>& rotors) {
  for (std::size_t j = 0; j < rotors.size(); ++j) {
    const std::string field = element_field("rotors", j);
    for (std::size_t i = 0; i < j; ++i) {
      const std::string other = element_field("rotors", i);
      if (rotors[j].motor_output == rotors[i].motor_output) {
        reader.fail(child_field(field, "motor_output"),
                    std::to_string(rotors[j].motor_output) + " is already used by " + other);
      }
      if (rotors[j].servo_output == rotors[i].servo_output) {
        reader.fail(child_field(field, "servo_output"),
                    std::to_string(rotors[j].servo_output) + " is already used by " + other);
      }
      if ((rotors[j].position_frd_m - rotors[i].position_frd_m).norm() < kMinRotorSpacing_m) {
        reader.fail(child_field(field, "position_frd_m"),
                    "coincides with " + other + " (closer than 1 mm)");
      }
    }
  }
}

}  // namespace

std::vector<RotorSpec> parse_rotors(const FieldReader& reader, const YAML::Node& rotor_defaults,
                                    const YAML::Node& rotors) {
  if (rotor_defaults.IsDefined()) check_rotor_defaults(reader, rotor_defaults);
  reader.expect_sequence(rotors, "rotors");
  if (rotors.size() < static_cast<std::size_t>(kMinRotors) ||
      rotors.size() > static_cast<std::size_t>(kMaxRotors)) {
    reader.fail("rotors", "must list between " + std::to_string(kMinRotors) + " and " +
                              std::to_string(kMaxRotors) + " rotors, got " +
                              std::to_string(rotors.size()));
  }
  std::vector<RotorSpec> out;
  out.reserve(rotors.size());
  for (std::size_t i = 0; i < rotors.size(); ++i) {
    out.push_back(read_rotor(reader, rotor_defaults, rotors[i], element_field("rotors", i)));
  }
  check_rotors_against_each_other(reader, out);
  return out;
}

}  // namespace omni::model::detail
