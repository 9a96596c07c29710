#include "omni/hal_sim/actuator_command_gate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

namespace omni::hal_sim {

namespace {
// Rounding in an allocator's own limit arithmetic must not trip the gate.
constexpr double kSlack = 1e-9;
}  // namespace

ActuatorCommandGate::ActuatorCommandGate(const model::VehicleSpec& vehicle)
    : rotor_count_(vehicle.rotors.size()) {
  for (std::size_t i = 0; i < rotor_count_; ++i) {
    const model::RotorSpec& r = vehicle.rotors[i];
    limits_[i] = {r.thrust_max_n, std::sqrt(r.thrust_max_n / r.k_T_n_per_rad2_s2), r.tilt_min_rad,
                  r.tilt_max_rad};
  }
  reset();
}

void ActuatorCommandGate::reset() {
  in_force_ = msg::ActuatorCommand{};
  in_force_.rotor_count = static_cast<std::uint8_t>(rotor_count_);
  origins_.restart();
}

ActuatorCommandGate::Verdict ActuatorCommandGate::reject(Verdict v, std::string reason) {
  ++rejected_;
  last_reason_ = std::move(reason);
  return v;
}

ActuatorCommandGate::Verdict ActuatorCommandGate::offer(const msg::ActuatorCommand& cmd,
                                                        std::uint32_t hal_clock_id,
                                                        std::uint64_t hal_now_ns) {
  if (cmd.rotor_count != rotor_count_) {
    return reject(Verdict::kWrongRotorCount,
                  fmt::format("rotor_count {}, the vehicle has {}", cmd.rotor_count, rotor_count_));
  }
  if (cmd.hdr.clock_id != hal_clock_id) {
    return reject(Verdict::kWrongClock, fmt::format("clock_id {}, the HAL runs clock {}",
                                                    cmd.hdr.clock_id, hal_clock_id));
  }
  for (std::size_t i = 0; i < rotor_count_; ++i) {
    const double values[3] = {cmd.thrust_n[i], cmd.speed_rad_s[i], cmd.tilt_rad[i]};
    const char* names[3] = {"thrust_n", "speed_rad_s", "tilt_rad"};
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(values[k])) {
        return reject(Verdict::kNotFinite, fmt::format("{}[{}] is not finite", names[k], i));
      }
    }
    const Limits& l = limits_[i];
    const auto out = [&](const char* field, double v, double lo, double hi) {
      return reject(Verdict::kOutOfRange,
                    fmt::format("{}[{}] = {:.6g} outside [{:.6g}, {:.6g}]", field, i, v, lo, hi));
    };
    if (cmd.thrust_n[i] < -kSlack || cmd.thrust_n[i] > l.thrust_max_n + kSlack) {
      return out("thrust_n", cmd.thrust_n[i], 0.0, l.thrust_max_n);
    }
    if (cmd.speed_rad_s[i] < -kSlack || cmd.speed_rad_s[i] > l.speed_max_rad_s * (1 + 1e-6)) {
      return out("speed_rad_s", cmd.speed_rad_s[i], 0.0, l.speed_max_rad_s);
    }
    if (cmd.tilt_rad[i] < l.tilt_min_rad - kSlack || cmd.tilt_rad[i] > l.tilt_max_rad + kSlack) {
      return out("tilt_rad", cmd.tilt_rad[i], l.tilt_min_rad, l.tilt_max_rad);
    }
  }
  if (cmd.hdr.origin_ns > hal_now_ns) {
    return reject(
        Verdict::kStampFromTheFuture,
        fmt::format("origin_ns {} is after the HAL's time ({})", cmd.hdr.origin_ns, hal_now_ns));
  }
  switch (origins_.judge(cmd.hdr.origin_ns)) {
    case msg::StampOrder::Verdict::kInOrder:
      break;
    case msg::StampOrder::Verdict::kNotAfter:
      return reject(Verdict::kStampWentBack,
                    fmt::format("origin_ns {} is older than the command in force ({})",
                                cmd.hdr.origin_ns, origins_.last_ns()));
    case msg::StampOrder::Verdict::kJumpedAhead:
      return reject(Verdict::kStampJumpedAhead,
                    fmt::format("origin_ns {} is more than 1 s after the command in force ({})",
                                cmd.hdr.origin_ns, origins_.last_ns()));
  }
  in_force_ = cmd;
  origins_.take(cmd.hdr.origin_ns);
  return Verdict::kAccepted;
}

const char* to_string(ActuatorCommandGate::Verdict verdict) {
  switch (verdict) {
    case ActuatorCommandGate::Verdict::kAccepted:
      return "accepted";
    case ActuatorCommandGate::Verdict::kWrongRotorCount:
      return "wrong rotor count";
    case ActuatorCommandGate::Verdict::kNotFinite:
      return "not finite";
    case ActuatorCommandGate::Verdict::kOutOfRange:
      return "out of range";
    case ActuatorCommandGate::Verdict::kWrongClock:
      return "wrong clock";
    case ActuatorCommandGate::Verdict::kStampWentBack:
      return "stamp went back";
    case ActuatorCommandGate::Verdict::kStampJumpedAhead:
      return "stamp jumped ahead";
    case ActuatorCommandGate::Verdict::kStampFromTheFuture:
      return "stamp from the future";
  }
  return "unknown";
}

}  // namespace omni::hal_sim
