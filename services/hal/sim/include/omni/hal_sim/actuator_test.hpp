#ifndef OMNI_HAL_SIM_ACTUATOR_TEST_HPP
#define OMNI_HAL_SIM_ACTUATOR_TEST_HPP

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "omni/model/actuator_model.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/msg/command.hpp"

namespace omni::hal_sim {

// What an actuator test asks for, in the terms of either HAL.
struct ActuatorTestRequest {
  std::size_t rotor = 0;
  bool servo = false;
  double value = 0.0;  // motor: thrust fraction; servo: tilt, rad
  double duration_s = 0.0;
};

// Why both HALs refuse an arm while a test runs.
inline constexpr const char* kArmDuringActuatorTest = "an actuator test is running (props off)";

// The checks both HALs make of the request itself: a rotor of the vehicle file, a known kind,
// a duration in (0, 3] s, a motor value in 0..1 and a finite tilt. Returns nullopt with
// `reason` otherwise. Whether the tilt is in range is the HAL's: the simulated servo turns
// between the vehicle file's tilt limits, the Pixhawk's output over its mapped range.
std::optional<ActuatorTestRequest> read_actuator_test(const msg::Command& cmd,
                                                      std::size_t rotor_count, std::string& reason);

// omnictl actuator-test on the simulated vehicle (CMD_ACTUATOR_TEST, the same request hal-px4
// turns into PX4's VEHICLE_CMD_ACTUATOR_TEST): param[0] rotor index of the vehicle file,
// param[1] value (motor: thrust fraction 0..1 of thrust_max_n; servo: tilt, rad), param[2]
// kind (0 motor, 1 servo), param[3] duration, s, in (0, 3].
//
// One actuator moves, the others stay stopped and neutral, for the duration in sim time; the
// props are off, so the rotors push nothing and the vehicle stays where it is while the
// feedback shows the motor spinning or the servo turning. This is the props-off bring-up in
// simulation: the same command, checks and refusals as on the Pixhawk.
class ActuatorTest {
 public:
  explicit ActuatorTest(const model::VehicleSpec& vehicle) : vehicle_(vehicle) {}

  // Starts the test at `now_s`, or returns ACK_REJECTED with `reason`. The caller has already
  // refused it while armed.
  std::uint8_t start(const msg::Command& cmd, double now_s, std::string& reason);
  // Ends a running test early (arming, kill).
  void stop() { active_ = false; }

  bool active() const { return active_; }
  // Requests refused for what they asked (a rotor the vehicle lacks, a value out of range), not
  // for a test still running: bad inputs, for the service to count.
  std::uint64_t bad_requests() const { return bad_requests_; }
  // True once the running test has lasted its duration at `now_s`; it is then over.
  bool expire(double now_s);
  // The command that flies this step: the tested actuator, the rest stopped (NaN) and neutral.
  void command(model::ActuatorCommand& out) const;

 private:
  const model::VehicleSpec& vehicle_;
  std::uint64_t bad_requests_ = 0;
  bool active_ = false;
  bool servo_ = false;
  int rotor_ = 0;
  double value_ = 0.0;
  double end_s_ = 0.0;
};

}  // namespace omni::hal_sim

#endif
