#include "omni/controller/mission.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "omni/model/field_reader.hpp"
#include "omni/msg/trajectory_setpoint.hpp"

namespace omni::controller {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kMaxFixedTiltDeg = 30.0;

struct Reader {
  std::string origin;

  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw MissionError(origin + ": " + field + ": " + why);
  }
  void only(const YAML::Node& node, const std::string& where,
            const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail(where, "expected a map");
    std::set<std::string> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) fail(where, "a key that is not a word");
      const auto key = kv.first.as<std::string>();
      if (!seen.insert(key).second) fail(where.empty() ? key : where + "." + key, "duplicate key");
      if (!allowed.count(key)) fail(where.empty() ? key : where + "." + key, "unknown key");
    }
  }
  double number(const YAML::Node& n, const std::string& field, double lo, double hi) const {
    const std::optional<double> read = model::detail::plain_number(n);
    if (!read) fail(field, "expected a number");
    const double v = *read;
    if (!std::isfinite(v)) fail(field, "must be finite");
    if (v < lo || v > hi) {
      std::ostringstream s;
      s << "must be within [" << lo << ", " << hi << "], got " << v;
      fail(field, s.str());
    }
    return v;
  }
  Eigen::Vector3d vector3(const YAML::Node& n, const std::string& field, double limit) const {
    if (!n.IsSequence() || n.size() != 3) fail(field, "expected [x, y, z]");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = number(n[i], field, -limit, limit);
    return v;
  }
  std::string text(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(field, "expected a word");
    return n.as<std::string>();
  }
  std::uint8_t attitude_mode(const YAML::Node& n, const std::string& field) const {
    const auto s = text(n, field);
    if (s == "level") return msg::ATTITUDE_LEVEL;
    if (s == "fixed") return msg::ATTITUDE_FIXED;
    if (s == "min_tilt") return msg::ATTITUDE_MIN_TILT;
    fail(field, "expected level, fixed or min_tilt, got '" + s + "'");
  }
};

}  // namespace

Mission parse_mission_yaml(const std::string& text, const std::string& origin) {
  const Reader r{origin};
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw MissionError(origin + ": not valid YAML: " + e.what());
  }
  r.only(root, "",
         {"name", "frame", "speed_max_m_s", "accel_max_m_s2", "yaw_rate_max_deg_s", "jerk_max_m_s3",
          "attitude", "geofence", "waypoints"});
  Mission m;
  m.name =
      root["name"] ? r.text(root["name"], "name") : std::filesystem::path(origin).stem().string();
  if (!root["frame"]) r.fail("frame", "required: takeoff or absolute");
  const auto frame = r.text(root["frame"], "frame");
  if (frame == "takeoff") {
    m.relative_to_takeoff = true;
  } else if (frame == "absolute") {
    m.relative_to_takeoff = false;
  } else {
    r.fail("frame", "expected takeoff or absolute, got '" + frame + "'");
  }
  if (!root["speed_max_m_s"]) r.fail("speed_max_m_s", "required");
  if (!root["accel_max_m_s2"]) r.fail("accel_max_m_s2", "required");
  m.limits.speed_max_m_s = r.number(root["speed_max_m_s"], "speed_max_m_s", 0.01, 10.0);
  m.limits.accel_max_m_s2 = r.number(root["accel_max_m_s2"], "accel_max_m_s2", 0.01, 10.0);
  if (root["yaw_rate_max_deg_s"])
    m.limits.yaw_rate_max_rad_s =
        r.number(root["yaw_rate_max_deg_s"], "yaw_rate_max_deg_s", 1.0, 360.0) * kDeg;
  if (root["jerk_max_m_s3"])
    m.limits.jerk_max_m_s3 = r.number(root["jerk_max_m_s3"], "jerk_max_m_s3", 0.1, 1000.0);
  const std::uint8_t default_mode =
      root["attitude"] ? r.attitude_mode(root["attitude"], "attitude") : msg::ATTITUDE_LEVEL;
  if (default_mode == msg::ATTITUDE_FIXED)
    r.fail("attitude", "fixed needs attitude_rp_deg per waypoint; set it there");
  if (root["geofence"]) {
    r.only(root["geofence"], "geofence", {"min_ned_m", "max_ned_m"});
    model::Geofence g;
    g.min_ned_m = r.vector3(root["geofence"]["min_ned_m"], "geofence.min_ned_m", 1e4);
    g.max_ned_m = r.vector3(root["geofence"]["max_ned_m"], "geofence.max_ned_m", 1e4);
    if (!(g.max_ned_m.array() > g.min_ned_m.array()).all())
      r.fail("geofence.max_ned_m", "must exceed min_ned_m on every axis");
    m.geofence = g;
  }
  const YAML::Node wps = root["waypoints"];
  if (!wps || !wps.IsSequence() || wps.size() == 0)
    r.fail("waypoints", "required: a list of at least one waypoint");
  if (wps.size() > kMaxWaypoints) r.fail("waypoints", "more than 256 waypoints");
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const std::string at = "waypoints[" + std::to_string(i) + "]";
    const YAML::Node w = wps[i];
    r.only(w, at, {"position_ned_m", "yaw_deg", "hold_s", "attitude", "attitude_rp_deg"});
    Waypoint wp;
    if (!w["position_ned_m"]) r.fail(at + ".position_ned_m", "required");
    wp.position_ned_m = r.vector3(w["position_ned_m"], at + ".position_ned_m", 1e4);
    wp.yaw_rad = w["yaw_deg"] ? r.number(w["yaw_deg"], at + ".yaw_deg", -360.0, 360.0) * kDeg : 0.0;
    wp.hold_s = w["hold_s"] ? r.number(w["hold_s"], at + ".hold_s", 0.0, 3600.0) : 0.0;
    wp.attitude_mode =
        w["attitude"] ? r.attitude_mode(w["attitude"], at + ".attitude") : default_mode;
    const Eigen::Quaterniond yaw(Eigen::AngleAxisd(wp.yaw_rad, Eigen::Vector3d::UnitZ()));
    if (wp.attitude_mode == msg::ATTITUDE_FIXED) {
      const YAML::Node rp = w["attitude_rp_deg"];
      if (!rp || !rp.IsSequence() || rp.size() != 2)
        r.fail(at + ".attitude_rp_deg", "attitude fixed needs [roll, pitch] in degrees");
      const double roll =
          r.number(rp[0], at + ".attitude_rp_deg", -kMaxFixedTiltDeg, kMaxFixedTiltDeg) * kDeg;
      const double pitch =
          r.number(rp[1], at + ".attitude_rp_deg", -kMaxFixedTiltDeg, kMaxFixedTiltDeg) * kDeg;
      wp.attitude = yaw * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    } else {
      if (w["attitude_rp_deg"]) r.fail(at + ".attitude_rp_deg", "only with attitude: fixed");
      wp.attitude = yaw;
    }
    m.waypoints.push_back(wp);
  }
  return m;
}

Mission load_mission_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw MissionError(path.string() + ": cannot open the mission file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_mission_yaml(text.str(), path.string());
}

MissionTrack::MissionTrack(const Mission& mission, const Eigen::Vector3d& start, double start_yaw,
                           const Eigen::Vector3d& takeoff_point) {
  Eigen::Vector3d from = start;
  double yaw = start_yaw;
  double t = 0.0;
  legs_.reserve(mission.waypoints.size());
  for (const Waypoint& w : mission.waypoints) {
    Leg leg;
    leg.target = mission.relative_to_takeoff ? Eigen::Vector3d(takeoff_point + w.position_ned_m)
                                             : w.position_ned_m;
    leg.segment = JerkLimitedSegment(from, yaw, leg.target, w.yaw_rad, mission.limits);
    leg.start_s = t;
    leg.hold_s = w.hold_s;
    leg.attitude_mode = w.attitude_mode;
    leg.attitude = w.attitude;
    t += leg.segment.duration_s() + w.hold_s;
    from = leg.target;
    yaw = w.yaw_rad;
    legs_.push_back(leg);
  }
  duration_ = t;
}

MissionTrack::Sample MissionTrack::sample(double t, Reference& out) const {
  Sample s;
  if (legs_.empty()) return s;
  std::size_t i = 0;
  while (i + 1 < legs_.size() && t >= legs_[i + 1].start_s) ++i;
  const Leg& leg = legs_[i];
  leg.segment.sample(t - leg.start_s, out);
  out.attitude_mode = leg.attitude_mode;
  out.attitude = leg.attitude;
  out.position_valid = out.velocity_valid = out.acceleration_valid = true;
  s.waypoint_index = static_cast<int>(i);
  s.complete = t >= duration_;
  return s;
}

}  // namespace omni::controller
