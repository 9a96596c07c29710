#include "omni/fly/flight_metrics.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include <numbers>
#include <unordered_map>

namespace omni::fly {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kTipOverDeg = 70.0;
constexpr double kCrashTouchdownM_s = 2.0;

double wrap_deg(double a) {
  while (a > 180.0) a -= 360.0;
  while (a < -180.0) a += 360.0;
  return a;
}

bool in_mission(const FlightRecord& r, std::uint64_t stamp) {
  if (r.mission_start_ns == 0 || stamp < r.mission_start_ns) return false;
  // A mission that never ended (a crash, a timeout, an interrupt) is scored to the end of the
  // recording: those are the flights whose figures matter most.
  return r.mission_end_ns == 0 || stamp <= r.mission_end_ns;
}

Percentiles percentiles(std::vector<std::uint64_t> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return static_cast<double>(v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]) *
           1e-3;
  };
  p.p50 = at(0.5);
  p.p99 = at(0.99);
  p.max = static_cast<double>(v.back()) * 1e-3;
  return p;
}

// The first stretch of a lossless mission longer than kMaxTruthGapNs with no ground_truth, as
// a reason, or "". A mission that never ended is judged up to its last sample.
std::string truth_gap(const FlightRecord& r) {
  if (r.mission_start_ns == 0) return {};
  std::vector<std::uint64_t> stamps;
  for (const auto& t : r.truth) {
    if (in_mission(r, t.hdr.stamp_ns)) stamps.push_back(t.hdr.stamp_ns);
  }
  if (stamps.empty()) return "no ground_truth over the mission";
  if (!r.lossless) return {};
  std::sort(stamps.begin(), stamps.end());  // arrival order, which a best-effort hop shuffles
  if (r.mission_end_ns != 0) stamps.push_back(r.mission_end_ns);
  std::uint64_t from = r.mission_start_ns;
  for (const std::uint64_t stamp : stamps) {
    if (stamp - from > kMaxTruthGapNs) {
      return fmt::format("no ground_truth from {:.3f} s to {:.3f} s of the mission",
                         static_cast<double>(from - r.mission_start_ns) * 1e-9,
                         static_cast<double>(stamp - r.mission_start_ns) * 1e-9);
    }
    from = stamp;
  }
  return {};
}

}  // namespace

EulerDeg euler_deg(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  EulerDeg e;
  e.roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y)) * kRadToDeg;
  e.pitch = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0)) * kRadToDeg;
  e.yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)) * kRadToDeg;
  return e;
}

FlightMetrics score(const FlightRecord& r) {
  FlightMetrics m;
  m.window_pos_max_m.assign(r.window_start_ns.size(), 0.0);
  std::unordered_map<std::uint64_t, const msg::TrajectorySetpoint*> reference_at;
  reference_at.reserve(r.reference.size());
  for (const auto& ref : r.reference) reference_at[ref.hdr.origin_ns] = &ref;

  double pos_sq = 0.0, tilt_sq = 0.0, yaw_sq = 0.0;
  std::uint64_t attitude_samples = 0, yaw_samples = 0;
  for (std::size_t i = 0; i < r.truth.size(); ++i) {
    const msg::GroundTruth& t = r.truth[i];
    bool finite = true;
    for (double v : t.position_ned_m) finite &= std::isfinite(v);
    for (double v : t.attitude_wxyz) finite &= std::isfinite(v);
    if (!finite) {
      m.crashed = true;
      m.crash_reason = "the true state is not finite";
      break;
    }
    const EulerDeg e = euler_deg(t.attitude_wxyz);
    const double x = t.attitude_wxyz[1], y = t.attitude_wxyz[2];
    const double tilt_deg =
        std::acos(std::clamp(1.0 - 2.0 * (x * x + y * y), -1.0, 1.0)) * kRadToDeg;
    if (tilt_deg > kTipOverDeg && !m.crashed) {
      m.crashed = true;
      m.crash_reason = "tipped over";
    }
    if (i > 0 && t.on_ground && !r.truth[i - 1].on_ground) {
      const double vz = r.truth[i - 1].velocity_ned_m_s[2];
      m.max_touchdown_speed_m_s = std::max(m.max_touchdown_speed_m_s, vz);
      if (vz > kCrashTouchdownM_s && !m.crashed) {
        m.crashed = true;
        m.crash_reason = "hit the ground at " + std::to_string(vz) + " m/s";
      }
    }
    if (!in_mission(r, t.hdr.stamp_ns)) continue;
    m.max_abs_roll_deg = std::max(m.max_abs_roll_deg, std::abs(e.roll));
    m.max_abs_pitch_deg = std::max(m.max_abs_pitch_deg, std::abs(e.pitch));
    tilt_sq += tilt_deg * tilt_deg;
    ++attitude_samples;
    const auto ref = reference_at.find(t.hdr.stamp_ns);
    if (ref == reference_at.end()) continue;
    const auto& p = ref->second->position_ned_m;
    const double err = std::hypot(t.position_ned_m[0] - p[0], t.position_ned_m[1] - p[1],
                                  t.position_ned_m[2] - p[2]);
    for (std::size_t w = 0; w < r.window_start_ns.size(); ++w) {
      const std::uint64_t w0 = r.window_start_ns[w];
      if (t.hdr.stamp_ns >= w0 && t.hdr.stamp_ns < w0 + kWindowNs) {
        m.window_pos_max_m[w] = std::max(m.window_pos_max_m[w], err);
      }
    }
    pos_sq += err * err;
    m.pos_max_m = std::max(m.pos_max_m, err);
    ++m.tracked_samples;
    const double yaw_err = wrap_deg(e.yaw - ref->second->yaw_rad * kRadToDeg);
    yaw_sq += yaw_err * yaw_err;
    ++yaw_samples;
  }
  if (m.tracked_samples > 0)
    m.pos_rms_m = std::sqrt(pos_sq / static_cast<double>(m.tracked_samples));
  if (attitude_samples > 0)
    m.rms_tilt_deg = std::sqrt(tilt_sq / static_cast<double>(attitude_samples));
  if (yaw_samples > 0) m.yaw_rms_deg = std::sqrt(yaw_sq / static_cast<double>(yaw_samples));

  std::uint64_t in = 0, saturated = 0;
  for (const auto& s : r.allocator) {
    if (!in_mission(r, s.hdr.origin_ns)) continue;
    ++in;
    saturated += s.saturated ? 1 : 0;
  }
  if (in > 0) m.saturated_fraction = static_cast<double>(saturated) / static_cast<double>(in);
  m.latency_us = percentiles(r.latency_ns);
  m.unscored_reason = truth_gap(r);
  if (m.unscored_reason.empty() && r.mission_start_ns != 0 && m.tracked_samples == 0) {
    m.unscored_reason = "no trajectory_reference for the mission's ground_truth";
  }
  return m;
}

std::string allocator_after(const std::vector<msg::AllocatorStatus>& statuses,
                            std::uint64_t after_ns) {
  // Recorded in arrival order, which a best-effort hop may shuffle: the earliest stamp decides.
  const msg::AllocatorStatus* first = nullptr;
  for (const auto& st : statuses) {
    if (st.hdr.stamp_ns > after_ns && (first == nullptr || st.hdr.stamp_ns < first->hdr.stamp_ns))
      first = &st;
  }
  return first == nullptr ? std::string() : std::string(first->allocator.view());
}

}  // namespace omni::fly
