#include "omni/hal_sim/scenario.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <span>
#include <sstream>

#include "omni/model/field_reader.hpp"
#include "omni/model/vehicle_file_error.hpp"
#include "omni/model/yaml_document.hpp"

namespace omni::hal_sim {
namespace {

using model::detail::child_field;
using model::detail::element_field;
using model::detail::FieldReader;
using model::detail::Range;

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Reads `key` of `map` into `out` when present; the reader throws naming the field otherwise.
template <class Read>
void optional(const YAML::Node& map, std::string_view key, const std::string& parent, Read read) {
  const YAML::Node node = map[std::string(key)];
  if (node) read(node, child_field(parent, key));
}

void parse_physics(const FieldReader& r, const YAML::Node& n, const std::string& f,
                   model::SimulatorOptions& out) {
  r.expect_map(n, f, {"dt_s", "com_offset", "tilt_thrust_loss", "lateral_drag_torque"});
  optional(n, "dt_s", f, [&](const YAML::Node& v, const std::string& p) {
    out.dt_s = r.number_in(v, p, Range::open_closed(0.0, 0.01));
  });
  optional(n, "com_offset", f,
           [&](const YAML::Node& v, const std::string& p) { out.com_offset = r.boolean(v, p); });
  optional(n, "tilt_thrust_loss", f, [&](const YAML::Node& v, const std::string& p) {
    out.tilt_thrust_loss = r.boolean(v, p);
  });
  optional(n, "lateral_drag_torque", f, [&](const YAML::Node& v, const std::string& p) {
    out.lateral_drag =
        r.boolean(v, p) ? model::LateralDragTorque::kInclude : model::LateralDragTorque::kExclude;
  });
}

void parse_initial(const FieldReader& r, const YAML::Node& n, const std::string& f,
                   InitialState& out) {
  r.expect_map(n, f, {"position_ned_m", "yaw_deg"});
  optional(n, "position_ned_m", f, [&](const YAML::Node& v, const std::string& p) {
    out.position_ned_m = r.vector3(v, p);
    if (out.position_ned_m.cwiseAbs().maxCoeff() > 1000.0) r.fail(p, "must be within 1 km");
  });
  optional(n, "yaw_deg", f, [&](const YAML::Node& v, const std::string& p) {
    out.yaw_rad = r.number_in(v, p, Range::closed(-180.0, 180.0)) * kDegToRad;
  });
}

Eigen::Vector3d bounded_vector(const FieldReader& r, const YAML::Node& v, const std::string& p,
                               double limit, const char* unit) {
  const Eigen::Vector3d out = r.vector3(v, p);
  if (out.cwiseAbs().maxCoeff() > limit) {
    r.fail(p, "each component must be within ±" + model::detail::format_number(limit) + " " + unit +
                  ", got " + model::detail::format_vector(out));
  }
  return out;
}

void parse_pulses(const FieldReader& r, const YAML::Node& n, const std::string& f,
                  std::vector<DisturbancePulse>& out) {
  r.expect_sequence(n, f);
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string e = element_field(f, i);
    const YAML::Node item = n[i];
    r.expect_map(item, e, {"t_s", "duration_s", "force_ned_n", "torque_frd_nm"});
    DisturbancePulse pulse;
    pulse.t_s =
        r.number_in(r.required(item, "t_s", e), child_field(e, "t_s"), Range::non_negative());
    pulse.duration_s = r.number_in(r.required(item, "duration_s", e), child_field(e, "duration_s"),
                                   Range::positive());
    optional(item, "force_ned_n", e, [&](const YAML::Node& v, const std::string& p) {
      pulse.force_ned_n = bounded_vector(r, v, p, 100.0, "N");
    });
    optional(item, "torque_frd_nm", e, [&](const YAML::Node& v, const std::string& p) {
      pulse.torque_frd_nm = bounded_vector(r, v, p, 20.0, "N·m");
    });
    out.push_back(pulse);
  }
}

void parse_imu(const FieldReader& r, const YAML::Node& n, const std::string& f, ImuConfig& out) {
  r.expect_map(n, f,
               {"rate_hz", "gyro_noise_density", "gyro_bias_walk", "accel_noise_density",
                "accel_bias_walk"});
  const auto number = [&](std::string_view key, double& into, const Range& range) {
    optional(n, key, f,
             [&](const YAML::Node& v, const std::string& p) { into = r.number_in(v, p, range); });
  };
  number("rate_hz", out.rate_hz, Range::open_closed(0.0, 8000.0));
  number("gyro_noise_density", out.gyro.noise_density_rad_s_sqrt_hz, Range::non_negative());
  number("gyro_bias_walk", out.gyro.bias_walk_rad_s2_sqrt_hz, Range::non_negative());
  number("accel_noise_density", out.accel.noise_density_m_s2_sqrt_hz, Range::non_negative());
  number("accel_bias_walk", out.accel.bias_walk_m_s3_sqrt_hz, Range::non_negative());
}

void parse_mocap(const FieldReader& r, const YAML::Node& n, const std::string& f,
                 MocapConfig& out) {
  r.expect_map(n, f,
               {"rate_hz", "latency_s", "position_sigma_m", "attitude_sigma_deg",
                "dropout_probability", "dropout_gap_frames", "dropouts", "dropout_mode",
                "outlier_probability", "outlier_position_m", "outlier_attitude_deg"});
  const auto number = [&](std::string_view key, double& into, const Range& range, double scale) {
    optional(n, key, f, [&](const YAML::Node& v, const std::string& p) {
      into = r.number_in(v, p, range) * scale;
    });
  };
  number("rate_hz", out.rate_hz, Range::open_closed(0.0, 1000.0), 1.0);
  number("latency_s", out.latency_s, Range::closed(0.0, 0.1), 1.0);
  number("position_sigma_m", out.position_sigma_m, Range::closed(0.0, 0.1), 1.0);
  number("attitude_sigma_deg", out.attitude_sigma_rad, Range::closed(0.0, 10.0), kDegToRad);
  number("dropout_probability", out.dropout_probability, Range::closed(0.0, 1.0), 1.0);
  number("outlier_probability", out.outlier_probability, Range::closed(0.0, 1.0), 1.0);
  number("outlier_position_m", out.outlier_position_m, Range::closed(0.0, 10.0), 1.0);
  number("outlier_attitude_deg", out.outlier_attitude_rad, Range::closed(0.0, 180.0), kDegToRad);
  optional(n, "dropout_gap_frames", f, [&](const YAML::Node& v, const std::string& p) {
    if (!v.IsSequence() || v.size() != 2) r.fail(p, "must be a list [min, max] of frame counts");
    out.dropout_gap_min_frames =
        static_cast<std::uint32_t>(r.integer_in(v[0], element_field(p, 0), 1, 100000));
    out.dropout_gap_max_frames =
        static_cast<std::uint32_t>(r.integer_in(v[1], element_field(p, 1), 1, 100000));
  });
  optional(n, "dropouts", f, [&](const YAML::Node& v, const std::string& p) {
    r.expect_sequence(v, p);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string e = element_field(p, i);
      r.expect_map(v[i], e, {"t0_s", "t1_s"});
      MocapDropoutWindow w;
      w.t0_s =
          r.number_in(r.required(v[i], "t0_s", e), child_field(e, "t0_s"), Range::non_negative());
      w.t1_s =
          r.number_in(r.required(v[i], "t1_s", e), child_field(e, "t1_s"), Range::non_negative());
      out.scheduled_dropouts.push_back(w);
    }
  });
  optional(n, "dropout_mode", f, [&](const YAML::Node& v, const std::string& p) {
    const std::string mode = r.string(v, p);
    if (mode == "not_delivered") {
      out.dropout_mode = MocapDropoutMode::kNotDelivered;
    } else if (mode == "invalid") {
      out.dropout_mode = MocapDropoutMode::kDeliveredInvalid;
    } else {
      r.fail(p, "must be not_delivered or invalid, got \"" + mode + "\"");
    }
  });
}

// Where a scenario file spells a sensor config's field otherwise (in other units, or one list
// for two fields).
struct FileSpelling {
  std::string_view config;
  std::string_view file;
};
constexpr FileSpelling kMocapSpellings[] = {
    {"scheduled_dropouts", "dropouts"},
    {"dropout_gap_min_frames", "dropout_gap_frames"},
    {"dropout_gap_max_frames", "dropout_gap_frames"},
    {"attitude_sigma_rad", "attitude_sigma_deg"},
    {"outlier_attitude_rad", "outlier_attitude_deg"},
};

// The sensor configs have their own cross-field checks; report them against the file, by the
// name the file gives the field.
void check_sensor(const FieldReader& r, const std::string& section, const std::string& problem,
                  std::span<const FileSpelling> spellings = {}) {
  if (problem.empty()) return;
  std::string field = problem.substr(0, problem.find(':'));
  for (const FileSpelling& s : spellings) {
    if (field.starts_with(s.config)) {
      field.replace(0, s.config.size(), s.file);
      break;
    }
  }
  r.fail(section + "." + field, problem.substr(problem.find(':') + 2));
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& origin) {
  const FieldReader r(origin);
  const YAML::Node root =
      model::detail::load_single_document(r, yaml_text, "a scenario ({} is the calm default)");
  Scenario s;
  try {
    r.expect_map(root, "", {"physics", "initial", "wind", "gusts", "pulses", "imu", "mocap"});
    optional(root, "physics", "",
             [&](const YAML::Node& n, const std::string& f) { parse_physics(r, n, f, s.physics); });
    optional(root, "initial", "",
             [&](const YAML::Node& n, const std::string& f) { parse_initial(r, n, f, s.initial); });
    optional(root, "wind", "", [&](const YAML::Node& n, const std::string& f) {
      r.expect_map(n, f, {"force_ned_n"});
      optional(n, "force_ned_n", f, [&](const YAML::Node& v, const std::string& p) {
        s.wind_force_ned_n = bounded_vector(r, v, p, 50.0, "N");
      });
    });
    optional(root, "gusts", "", [&](const YAML::Node& n, const std::string& f) {
      r.expect_map(n, f, {"sigma_n", "time_constant_s"});
      optional(n, "sigma_n", f, [&](const YAML::Node& v, const std::string& p) {
        s.gusts.sigma_n = r.number_in(v, p, Range::closed(0.0, 50.0));
      });
      optional(n, "time_constant_s", f, [&](const YAML::Node& v, const std::string& p) {
        s.gusts.time_constant_s = r.number_in(v, p, Range::open_closed(0.0, 1000.0));
      });
    });
    optional(root, "pulses", "",
             [&](const YAML::Node& n, const std::string& f) { parse_pulses(r, n, f, s.pulses); });
    optional(root, "imu", "",
             [&](const YAML::Node& n, const std::string& f) { parse_imu(r, n, f, s.imu); });
    optional(root, "mocap", "",
             [&](const YAML::Node& n, const std::string& f) { parse_mocap(r, n, f, s.mocap); });
  } catch (const YAML::Exception& error) {
    r.fail("", std::string("unexpected YAML error: ") + error.what());
  }
  check_sensor(r, "imu", validate(s.imu));
  check_sensor(r, "mocap", validate(s.mocap), kMocapSpellings);
  return s;
}

Scenario load_scenario_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw model::VehicleFileError(path, "", "no such scenario file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw model::VehicleFileError(path, "", std::string("cannot open: ") + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path);
}

void apply_seed(Scenario& scenario, std::uint64_t seed) {
  // Each model mixes the seed with its own stream ids, so one seed is enough for all.
  scenario.imu.seed = seed;
  scenario.mocap.seed = seed;
}

}  // namespace omni::hal_sim
