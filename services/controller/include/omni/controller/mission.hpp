#ifndef OMNI_CONTROLLER_MISSION_HPP
#define OMNI_CONTROLLER_MISSION_HPP

// Waypoint missions (deploy/missions/*.yaml; the format is described in
// deploy/missions/square.yaml) and the trajectory that flies them: one
// rest-to-rest jerk-limited segment to each waypoint, then its hold.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omni/controller/control_types.hpp"
#include "omni/controller/jerk_limited_segment.hpp"
#include "omni/model/vehicle.hpp"

namespace omni::controller {

class MissionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Waypoint {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  std::uint8_t attitude_mode = 0;                                // msg::ATTITUDE_*
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // ATTITUDE_FIXED, yaw included
  double hold_s = 0.0;
};

struct Mission {
  std::string name;
  // true: positions are NED offsets from the take-off point (the position at
  // CMD_TAKEOFF); false: world NED positions.
  bool relative_to_takeoff = true;
  SegmentLimits limits;
  std::vector<Waypoint> waypoints;
  std::optional<model::Geofence> geofence;  // world NED, relative missions too
};

inline constexpr std::size_t kMaxWaypoints = 256;

// Throws MissionError naming the file, the field and the reason.
Mission load_mission_file(const std::filesystem::path& path);
Mission parse_mission_yaml(const std::string& text, const std::string& origin);

// The mission's flight from a start pose: built once (allocates), sampled per
// state (does not).
class MissionTrack {
 public:
  MissionTrack() = default;
  MissionTrack(const Mission& mission, const Eigen::Vector3d& start, double start_yaw,
               const Eigen::Vector3d& takeoff_point);

  struct Sample {
    int waypoint_index = -1;
    bool complete = false;
  };
  // The reference at t seconds after the start.
  Sample sample(double t, Reference& out) const;
  double duration_s() const { return duration_; }
  std::size_t waypoint_count() const { return legs_.size(); }
  // The world position of waypoint i.
  const Eigen::Vector3d& target(std::size_t i) const { return legs_[i].target; }

 private:
  struct Leg {
    JerkLimitedSegment segment;
    Eigen::Vector3d target;
    double start_s = 0.0;
    double hold_s = 0.0;
    std::uint8_t attitude_mode = 0;
    Eigen::Quaterniond attitude;
  };
  std::vector<Leg> legs_;
  double duration_ = 0.0;
};

}  // namespace omni::controller

#endif
