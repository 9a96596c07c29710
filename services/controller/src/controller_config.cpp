#include "omni/controller/controller_config.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "omni/model/field_reader.hpp"
#include "omni/msg/wrench_setpoint.hpp"

namespace omni::controller {

namespace {

constexpr double kDeg = 0.017453292519943295;
void add_axis(ParamRef*& out, const char* p, const char* i, const char* d, const char* ff,
              const char* imax, AxisRateGains& g) {
  *out++ = {p, &g.p, 0.0, 5.0, 1.0};
  *out++ = {i, &g.i, 0.0, 10.0, 1.0};
  *out++ = {d, &g.d, 0.0, 1.0, 1.0};
  *out++ = {ff, &g.ff, 0.0, 5.0, 1.0};
  *out++ = {imax, &g.integrator_max, 0.0, 1.0, 1.0};
}

}  // namespace

ParamTable param_table(ControllerConfig& c) {
  ParamTable t{};
  ParamRef* o = t.data();
  *o++ = {"position.xy_p", &c.pos_xy_p, 0.0, 10.0, 1.0};
  *o++ = {"position.z_p", &c.pos_z_p, 0.0, 10.0, 1.0};
  *o++ = {"velocity.xy_p", &c.vel_xy_p, 0.0, 20.0, 1.0};
  *o++ = {"velocity.xy_i", &c.vel_xy_i, 0.0, 20.0, 1.0};
  *o++ = {"velocity.xy_d", &c.vel_xy_d, 0.0, 5.0, 1.0};
  *o++ = {"velocity.z_p", &c.vel_z_p, 0.0, 20.0, 1.0};
  *o++ = {"velocity.z_i", &c.vel_z_i, 0.0, 20.0, 1.0};
  *o++ = {"velocity.z_d", &c.vel_z_d, 0.0, 5.0, 1.0};
  *o++ = {"velocity.integrator_max_m_s2", &c.vel_integrator_max_m_s2, 0.0, 10.0, 1.0};
  *o++ = {"velocity.xy_max_m_s", &c.vel_xy_max_m_s, 0.05, 20.0, 1.0};
  *o++ = {"velocity.z_up_max_m_s", &c.vel_z_up_max_m_s, 0.05, 10.0, 1.0};
  *o++ = {"velocity.z_down_max_m_s", &c.vel_z_down_max_m_s, 0.05, 10.0, 1.0};
  *o++ = {"acceleration.tilt_max_deg", &c.tilt_max_rad, 1.0, 80.0, kDeg};
  *o++ = {"acceleration.omni_xy_max_m_s2", &c.omni_accel_xy_max_m_s2, 0.0, 20.0, 1.0};
  *o++ = {"acceleration.z_up_max_m_s2", &c.accel_z_up_max_m_s2, 0.1, 20.0, 1.0};
  *o++ = {"acceleration.z_down_max_m_s2", &c.accel_z_down_max_m_s2, 0.1, 9.0, 1.0};
  *o++ = {"attitude.roll_p", &c.att_roll_p, 0.0, 20.0, 1.0};
  *o++ = {"attitude.pitch_p", &c.att_pitch_p, 0.0, 20.0, 1.0};
  *o++ = {"attitude.yaw_p", &c.att_yaw_p, 0.0, 20.0, 1.0};
  *o++ = {"attitude.roll_rate_max_deg_s", &c.rate_roll_max_rad_s, 1.0, 1800.0, kDeg};
  *o++ = {"attitude.pitch_rate_max_deg_s", &c.rate_pitch_max_rad_s, 1.0, 1800.0, kDeg};
  *o++ = {"attitude.yaw_rate_max_deg_s", &c.rate_yaw_max_rad_s, 1.0, 1800.0, kDeg};
  add_axis(o, "rate.roll.p", "rate.roll.i", "rate.roll.d", "rate.roll.ff",
           "rate.roll.integrator_max", c.rate_roll);
  add_axis(o, "rate.pitch.p", "rate.pitch.i", "rate.pitch.d", "rate.pitch.ff",
           "rate.pitch.integrator_max", c.rate_pitch);
  add_axis(o, "rate.yaw.p", "rate.yaw.i", "rate.yaw.d", "rate.yaw.ff", "rate.yaw.integrator_max",
           c.rate_yaw);
  *o++ = {"rate.d_cutoff_hz", &c.rate_d_cutoff_hz, 1.0, 500.0, 1.0};
  *o++ = {"flight.takeoff_height_m", &c.takeoff_height_m, 0.2, 10.0, 1.0};
  *o++ = {"flight.takeoff_speed_m_s", &c.takeoff_speed_m_s, 0.05, 3.0, 1.0};
  *o++ = {"flight.land_speed_m_s", &c.land_speed_m_s, 0.05, 2.0, 1.0};
  *o++ = {"flight.land_touchdown_speed_m_s", &c.land_touchdown_speed_m_s, 0.01, 1.0, 1.0};
  *o++ = {"flight.land_touchdown_time_s", &c.land_touchdown_time_s, 0.0, 10.0, 1.0};
  *o++ = {"flight.mission_speed_max_m_s", &c.mission_speed_max_m_s, 0.05, 10.0, 1.0};
  *o++ = {"flight.mission_accel_max_m_s2", &c.mission_accel_max_m_s2, 0.05, 10.0, 1.0};
  *o++ = {"failsafe.degraded_hold_after_s", &c.degraded_hold_after_s, 0.0, 60.0, 1.0};
  *o++ = {"failsafe.degraded_land_after_s", &c.degraded_land_after_s, 0.0, 600.0, 1.0};
  *o++ = {"failsafe.fence_land_after_s", &c.fence_land_after_s, 0.0, 600.0, 1.0};
  *o++ = {"failsafe.lost_descent_m_s", &c.lost_descent_m_s, 0.05, 2.0, 1.0};
  *o++ = {"failsafe.max_altitude_m", &c.max_altitude_m, 0.2, 1000.0, 1.0};
  *o++ = {"failsafe.max_speed_m_s", &c.max_speed_m_s, 0.1, 50.0, 1.0};
  *o++ = {"failsafe.battery_low", &c.battery_low, 0.0, 1.0, 1.0};
  *o++ = {"failsafe.hal_timeout_s", &c.hal_timeout_s, 0.0, 60.0, 1.0};
  *o++ = {"failsafe.offboard_timeout_s", &c.offboard_timeout_s, 0.01, 10.0, 1.0};
  if (o != t.data() + t.size()) throw std::logic_error("controller param table size");
  return t;
}

namespace {

std::string describe(const ParamRef& p) {
  std::ostringstream s;
  s << "must be within [" << p.min << ", " << p.max << "]";
  return s.str();
}

void check_relations(const ControllerConfig& c) {
  if (c.degraded_land_after_s < c.degraded_hold_after_s)
    throw ConfigError(
        "failsafe.degraded_land_after_s: must not be less than failsafe.degraded_hold_after_s");
  // Else a take-off at the configured height would be refused on every flight.
  if (c.takeoff_height_m > c.max_altitude_m)
    throw ConfigError("flight.takeoff_height_m: must not be above failsafe.max_altitude_m");
}

void assign_param(ControllerConfig& config, std::string_view name, double value);

void walk(const YAML::Node& node, const std::string& prefix, ControllerConfig& config,
          const std::string& origin) {
  std::set<std::string> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar())
      throw ConfigError(origin + ": " + prefix + ": a key that is not a word");
    const std::string key =
        prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    if (!seen.insert(key).second) throw ConfigError(origin + ": " + key + ": duplicate key");
    if (kv.second.IsMap()) {
      walk(kv.second, key, config, origin);
      continue;
    }
    if (!kv.second.IsScalar())
      throw ConfigError(origin + ": " + key + ": expected a number or a map");
    if (key == "control_mode") {
      const auto text = kv.second.as<std::string>();
      if (text == "omni") {
        config.control_mode = msg::CONTROL_MODE_OMNI;
      } else if (text == "conventional") {
        config.control_mode = msg::CONTROL_MODE_CONVENTIONAL;
      } else {
        throw ConfigError(origin + ": control_mode: expected omni or conventional, got '" + text +
                          "'");
      }
      continue;
    }
    const std::optional<double> value = model::detail::plain_number(kv.second);
    if (!value) {
      throw ConfigError(origin + ": " + key + ": expected a number, got " +
                        model::detail::describe_node(kv.second));
    }
    try {
      // The relations between parameters are checked once the whole file is read: checked as
      // each key is read, they would depend on the order of the keys.
      assign_param(config, key, *value);
    } catch (const ConfigError& e) {
      throw ConfigError(origin + ": " + e.what());
    }
  }
}

void assign_param(ControllerConfig& config, std::string_view name, double value) {
  if (!std::isfinite(value)) throw ConfigError(std::string(name) + ": value is not finite");
  if (name == "control_mode") {
    if (value != msg::CONTROL_MODE_OMNI && value != msg::CONTROL_MODE_CONVENTIONAL)
      throw ConfigError("control_mode: must be 0 (omni) or 1 (conventional)");
    config.control_mode = static_cast<std::uint8_t>(value);
    return;
  }
  const ParamTable table = param_table(config);
  for (const ParamRef& p : table) {
    if (name != p.name) continue;
    if (value < p.min || value > p.max)
      throw ConfigError(std::string(name) + ": " + describe(p) + ", got " + std::to_string(value));
    *p.value = value * p.scale;
    return;
  }
  throw ConfigError(std::string(name) + ": unknown parameter");
}

}  // namespace

void set_param(ControllerConfig& config, std::string_view name, double value) {
  ControllerConfig changed = config;
  assign_param(changed, name, value);
  check_relations(changed);
  config = changed;
}

ControllerConfig parse_controller_config(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": not valid YAML: " + e.what());
  }
  ControllerConfig config;
  // An empty file is more often a truncated or wrong one than a wish for the defaults.
  if (root.IsNull())
    throw ConfigError(origin + ": is empty (no settings): write {} to take every default");
  if (!root.IsMap()) throw ConfigError(origin + ": expected a map at the top level");
  walk(root, "", config, origin);
  try {
    check_relations(config);
  } catch (const ConfigError& e) {
    throw ConfigError(origin + ": " + e.what());
  }
  return config;
}

ControllerConfig load_controller_config(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open the controller file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_controller_config(text.str(), path.string());
}

}  // namespace omni::controller
