# The paper's experiment: a 2 m square at 1.5 m above the take-off point, level attitude, stopping
# at each corner. In conventional mode this tilts the vehicle by up to about 11 degrees; in omni
# mode it stays level (2 m/s^2 is inside the allocator's level envelope).
#
# Mission file format (read by omni-controller on CMD_MISSION, `omnictl mission FILE`):
#   name                optional  default: the file name
#   frame               required  takeoff: positions are NED offsets from the take-off point (where
#                                 the vehicle was at CMD_TAKEOFF); absolute: world NED positions
#   speed_max_m_s       required  (0, 10]; each leg is a rest-to-rest jerk-limited segment
#   accel_max_m_s2      required  (0, 10]  (double S) that stays within these limits
#   jerk_max_m_s3       optional  default 10
#   yaw_rate_max_deg_s  optional  default 45
#   attitude            optional  level (default) | min_tilt: the strategy of every waypoint
#   geofence            optional  {min_ned_m, max_ned_m}, world NED; intersected with the vehicle's
#   waypoints           required  1 to 256 entries, flown in order, each with
#     position_ned_m    required  [x, y, z], m
#     yaw_deg           optional  default 0
#     hold_s            optional  time to stay at the waypoint, default 0
#     attitude          optional  level | fixed | min_tilt, overrides the mission's
#     attitude_rp_deg   with fixed: [roll, pitch] in degrees, within +-30 (yaw is yaw_deg)
# Every waypoint must lie inside the geofence and below failsafe.max_altitude_m, else the mission is
# refused with the waypoint named; so must the vehicle where it starts the mission. After the last
# hold the vehicle holds there (mission_complete).
name: square
frame: takeoff
speed_max_m_s: 1.0
accel_max_m_s2: 2.0
attitude: level
waypoints:
  - {position_ned_m: [2.0, 0.0, -1.5], yaw_deg: 0.0, hold_s: 2.0}
  - {position_ned_m: [2.0, 2.0, -1.5], yaw_deg: 0.0, hold_s: 2.0}
  - {position_ned_m: [0.0, 2.0, -1.5], yaw_deg: 0.0, hold_s: 2.0}
  - {position_ned_m: [0.0, 0.0, -1.5], yaw_deg: 0.0, hold_s: 2.0}
