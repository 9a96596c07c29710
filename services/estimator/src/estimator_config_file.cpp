#include "omni/estimator/estimator_config_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "omni/model/field_reader.hpp"

namespace omni::estimator {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// One section's known keys, each with what to do with its node.
using Setters = std::map<std::string, std::function<void(const YAML::Node&)>>;

void read_section(const YAML::Node& root, const std::string& section, const Setters& setters,
                  const std::string& where) {
  const YAML::Node node = root[section];
  if (!node) return;
  if (!node.IsMap()) throw std::invalid_argument(where + section + ": must be a mapping");
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!seen.insert(key).second) {
      throw std::invalid_argument(where + section + "." + key + ": duplicate key");
    }
    const auto it = setters.find(key);
    if (it == setters.end()) {
      throw std::invalid_argument(where + section + "." + key + ": unknown setting");
    }
    try {
      it->second(kv.second);
    } catch (const YAML::Exception&) {
      throw std::invalid_argument(where + section + "." + key + ": not a number of the right kind");
    } catch (const std::domain_error& e) {
      // Judged here, under the name the file gives it (degrees, not the radians it is kept in).
      throw std::invalid_argument(where + section + "." + key + ": " + e.what());
    }
  }
}

double number(const YAML::Node& n) {
  const std::optional<double> v = model::detail::plain_number(n);
  if (!v) throw std::domain_error("must be a number, got " + model::detail::describe_node(n));
  return *v;
}

// Every real-valued setting is a positive quantity; `max` keeps the derived nanosecond figures
// within 64 bits.
auto real(double& out, double scale = 1.0, double max = 1e12) {
  return [&out, scale, max](const YAML::Node& n) {
    const double v = number(n);
    if (!(std::isfinite(v) && v > 0.0 && v <= max)) {
      std::ostringstream why;
      why << "must be finite, > 0 and <= " << max << " (got " << v << ")";
      throw std::domain_error(why.str());
    }
    out = v * scale;
  };
}
auto bounded(double& out, double lo, double hi) {
  return [&out, lo, hi](const YAML::Node& n) {
    const double v = number(n);
    if (!(std::isfinite(v) && v >= lo && v <= hi)) {
      std::ostringstream why;
      why << "must be within [" << lo << ", " << hi << "] (got " << v << ")";
      throw std::domain_error(why.str());
    }
    out = v;
  };
}
template <class T>
auto whole(T& out) {
  return [&out](const YAML::Node& n) {
    const std::optional<long long> read = model::detail::plain_integer(n);
    if (!read) {
      throw std::domain_error("must be a whole number, got " + model::detail::describe_node(n));
    }
    const long long v = *read;
    if (v < 0) throw std::domain_error("must not be negative (got " + std::to_string(v) + ")");
    if (static_cast<unsigned long long>(v) > std::numeric_limits<T>::max()) {
      throw std::domain_error("too large (got " + std::to_string(v) + ")");
    }
    out = static_cast<T>(v);
  };
}

}  // namespace

PipelineConfig load_estimator_config(const std::string& path) {
  const std::string where = path + ": ";
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(where + e.what());
  }
  PipelineConfig c;
  // An empty file is more often a truncated or wrong one than a wish for the defaults.
  if (!root || root.IsNull())
    throw std::invalid_argument(where + "is empty (no settings): write {} to take every default");
  if (!root.IsMap()) throw std::invalid_argument(where + "must be a mapping of sections");
  static const char* const kSections[] = {"imu", "mocap", "initial", "filter", "limits", "status"};
  std::set<std::string> seen;
  for (const auto& kv : root) {
    const std::string s = kv.first.as<std::string>();
    if (!seen.insert(s).second) throw std::invalid_argument(where + s + ": duplicate section");
    if (std::find(std::begin(kSections), std::end(kSections), s) == std::end(kSections)) {
      throw std::invalid_argument(where + s + ": unknown section");
    }
  }
  FilterConfig& f = c.filter;
  read_section(root, "imu",
               {{"gyro_noise_density_rad_s_sqrt_hz", real(f.imu.gyro_noise_density_rad_s_sqrt_hz)},
                {"gyro_bias_walk_rad_s2_sqrt_hz", real(f.imu.gyro_bias_walk_rad_s2_sqrt_hz)},
                {"accel_noise_density_m_s2_sqrt_hz", real(f.imu.accel_noise_density_m_s2_sqrt_hz)},
                {"accel_bias_walk_m_s3_sqrt_hz", real(f.imu.accel_bias_walk_m_s3_sqrt_hz)}},
               where);
  read_section(root, "mocap",
               {{"position_sigma_m", real(f.mocap.position_sigma_m)},
                {"attitude_sigma_deg", real(f.mocap.attitude_sigma_rad, kDeg)}},
               where);
  read_section(root, "initial",
               {{"position_m", real(f.initial.position_m)},
                {"velocity_m_s", real(f.initial.velocity_m_s)},
                {"attitude_deg", real(f.initial.attitude_rad, kDeg)},
                {"gyro_bias_rad_s", real(f.initial.gyro_bias_rad_s)},
                {"accel_bias_m_s2", real(f.initial.accel_bias_m_s2)}},
               where);
  read_section(root, "filter",
               {{"history_length", whole(f.history_length)},
                {"pending_poses", whole(f.pending_poses)},
                {"gate_nis", real(f.gate_nis)},
                {"degraded_after_s", real(f.degraded_after_s)},
                {"lost_after_s", real(f.lost_after_s)},
                {"init_poses", whole(f.init_poses)},
                {"init_agreement_m", real(f.init_agreement_m)},
                {"init_agreement_deg", real(f.init_agreement_rad, kDeg)},
                {"reset_after_rejections", whole(f.reset_after_rejections)},
                {"reset_agreement_m", real(f.reset_agreement_m)},
                {"max_imu_gap_s", real(f.max_imu_gap_s)}},
               where);
  read_section(root, "limits",
               {{"max_gyro_rad_s", real(c.limits.max_gyro_rad_s)},
                {"max_accel_m_s2", real(c.limits.max_accel_m_s2)},
                {"max_position_m", real(c.limits.pose.max_position_m)},
                {"quaternion_norm_tolerance", real(c.limits.pose.quaternion_norm_tolerance)}},
               where);
  double status_rate_hz = 1e9 / static_cast<double>(c.status_period_ns);
  double max_pose_lead_s = static_cast<double>(c.max_pose_lead_ns) * 1e-9;
  read_section(root, "status",
               {{"rate_hz", bounded(status_rate_hz, 0.1, 1000.0)},
                {"max_pose_lead_s", bounded(max_pose_lead_s, 1e-3, 60.0)}},
               where);

  if (const std::string problem = validate(f); !problem.empty()) {
    throw std::invalid_argument(where + problem);
  }
  const std::pair<const char*, double> limits[] = {
      {"limits.max_gyro_rad_s", c.limits.max_gyro_rad_s},
      {"limits.max_accel_m_s2", c.limits.max_accel_m_s2},
      {"limits.max_position_m", c.limits.pose.max_position_m},
      {"limits.quaternion_norm_tolerance", c.limits.pose.quaternion_norm_tolerance},
      {"status.rate_hz", status_rate_hz},
      {"status.max_pose_lead_s", max_pose_lead_s}};
  for (const auto& [field, v] : limits) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw std::invalid_argument(where + field + ": must be finite and > 0 (got " +
                                  std::to_string(v) + ")");
    }
  }
  // A tolerance of 1 takes the zero quaternion some drivers send for "not tracked".
  if (!(c.limits.pose.quaternion_norm_tolerance < 0.5)) {
    throw std::invalid_argument(where + "limits.quaternion_norm_tolerance: must be < 0.5 (got " +
                                std::to_string(c.limits.pose.quaternion_norm_tolerance) + ")");
  }
  c.status_period_ns = static_cast<std::uint64_t>(std::llround(1e9 / status_rate_hz));
  c.max_pose_lead_ns = static_cast<std::uint64_t>(std::llround(max_pose_lead_s * 1e9));
  return c;
}

}  // namespace omni::estimator
