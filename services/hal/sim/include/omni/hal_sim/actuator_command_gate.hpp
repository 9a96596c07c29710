#ifndef OMNI_HAL_SIM_ACTUATOR_COMMAND_GATE_HPP
#define OMNI_HAL_SIM_ACTUATOR_COMMAND_GATE_HPP

#include <array>
#include <cstdint>
#include <string>

#include "omni/model/vehicle.hpp"
#include "omni/msg/actuator_command.hpp"
#include "omni/msg/stamp_order.hpp"

namespace omni::hal_sim {

// The last check before the actuators: an actuator_command is applied only
// when every used slot is finite and within the vehicle file's limits, the
// rotor count matches, it is on the HAL's clock and it neither goes back in
// time nor answers a sample the HAL has not yet taken. Anything else is rejected, counted and
// described, and the last good command stays in force, so no NaN or out-of-range value ever reaches
// a motor or servo.
class ActuatorCommandGate {
 public:
  explicit ActuatorCommandGate(const model::VehicleSpec& vehicle);

  enum class Verdict : std::uint8_t {
    kAccepted,
    kWrongRotorCount,
    kNotFinite,
    kOutOfRange,
    kWrongClock,
    kStampWentBack,
    kStampJumpedAhead,
    kStampFromTheFuture,
  };
  // On acceptance the command becomes the one in force. `hal_now_ns` is the HAL's own time: an
  // origin after it names a sample the HAL never published, and taken in force it would hold
  // the command watchdog off (its age would count from the future) and lock every real command
  // out as older.
  Verdict offer(const msg::ActuatorCommand& cmd, std::uint32_t hal_clock_id,
                std::uint64_t hal_now_ns);

  const msg::ActuatorCommand& in_force() const { return in_force_; }
  bool has_command() const { return origins_.started(); }
  std::uint64_t rejected() const { return rejected_; }
  // Why the last rejection happened, naming the field and rotor.
  const std::string& last_reason() const { return last_reason_; }
  // Forget the command in force (disarm, a new clock): motors stop.
  void reset();

 private:
  Verdict reject(Verdict v, std::string reason);

  struct Limits {
    double thrust_max_n;
    double speed_max_rad_s;
    double tilt_min_rad;
    double tilt_max_rad;
  };
  std::size_t rotor_count_;
  std::array<Limits, model::kMaxRotors> limits_{};
  msg::ActuatorCommand in_force_{};
  msg::StampOrder origins_{/*equal_allowed=*/true};
  std::uint64_t rejected_ = 0;
  std::string last_reason_;
};

const char* to_string(ActuatorCommandGate::Verdict verdict);

}  // namespace omni::hal_sim

#endif
