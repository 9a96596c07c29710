#ifndef OMNI_FLY_FLIGHT_METRICS_HPP
#define OMNI_FLY_FLIGHT_METRICS_HPP

#include <cstdint>
#include <string>
#include <vector>

#include "omni/msg/actuator_command.hpp"
#include "omni/msg/allocator_status.hpp"
#include "omni/msg/clock.hpp"
#include "omni/msg/trajectory_setpoint.hpp"

namespace omni::fly {

// What a scripted flight recorded, in memory, for scoring.
struct FlightRecord {
  std::vector<msg::GroundTruth> truth;
  std::vector<msg::TrajectorySetpoint> reference;  // trajectory_reference, by origin_ns
  std::vector<msg::AllocatorStatus> allocator;
  std::vector<msg::ActuatorCommand> actuator;
  std::vector<std::uint64_t> latency_ns;  // imu receipt to its actuator_command's receipt
  // The mission phase, in data time: from the mission's acknowledged start to the end of the
  // last waypoint's hold. Zero when the mission never started or never ended; one that started
  // and never ended is scored to the end of the recording.
  std::uint64_t mission_start_ns = 0;
  std::uint64_t mission_end_ns = 0;
  // Starts (data time) of 0.5 s windows to report the worst tracking error in, e.g. after
  // each live allocator swap.
  std::vector<std::uint64_t> window_start_ns;
  // Stepped by the recorder itself (hal-sim in lockstep), so that every stream is kept until
  // the recording has it: a stretch without ground_truth is then a loss, not the recorder
  // falling behind a physics that does not wait for it.
  bool lossless = false;
};

struct Percentiles {
  double p50 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
};

struct FlightMetrics {
  // Tracking of the true position against the reference of the same step, over the mission.
  double pos_rms_m = 0.0;
  double pos_max_m = 0.0;
  std::uint64_t tracked_samples = 0;
  double max_abs_roll_deg = 0.0;
  double max_abs_pitch_deg = 0.0;
  double rms_tilt_deg = 0.0;  // angle of body z from the vertical
  double yaw_rms_deg = 0.0;   // against the reference yaw
  Percentiles latency_us;
  double saturated_fraction = 0.0;  // allocator_status with `saturated`, over the mission
  // A crash: not finite, tipped over (tilt > 70 deg), or a touchdown faster than 2 m/s.
  bool crashed = false;
  std::string crash_reason;
  double max_touchdown_speed_m_s = 0.0;
  std::vector<double> window_pos_max_m;  // one per FlightRecord::window_start_ns
  // Why the mission's figures cannot be trusted, or "": no ground_truth over it, or, lossless,
  // a stretch of it without (a recorder that matched the physics late, a lost stream); or no
  // trajectory_reference to track against. Tracking, attitude and the crash check all come
  // from ground_truth, so such a flight would report a clean mission it never saw.
  std::string unscored_reason;
};

// The longest stretch of a lossless mission ground_truth may leave uncovered: many steps at any
// physics rate (250 Hz to 1 kHz), and far under a waypoint's hold.
inline constexpr std::uint64_t kMaxTruthGapNs = 250'000'000;

inline constexpr std::uint64_t kWindowNs = 500'000'000;

FlightMetrics score(const FlightRecord& record);

// The allocator named by the first allocator_status stamped after `after_ns`, or "" when none
// was. A swap's ack says the allocator took the request; what it then flew is in its next status
// (a swap overtaken by a control mode its allocator refuses is dropped, and the old one goes on).
std::string allocator_after(const std::vector<msg::AllocatorStatus>& statuses,
                            std::uint64_t after_ns);

// Roll, pitch, yaw (ZYX, as PX4 reports them) of a body-to-NED quaternion, in degrees.
struct EulerDeg {
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
};
EulerDeg euler_deg(const std::array<double, 4>& wxyz);

}  // namespace omni::fly

#endif
