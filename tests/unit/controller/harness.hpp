#ifndef OMNI_TESTS_CONTROLLER_HARNESS_HPP
#define OMNI_TESTS_CONTROLLER_HARNESS_HPP

// Drives the Controller with synthetic inputs: a state stream at 1 kHz of
// data time whose content the test sets, a hal_status and commands.

#include <cstring>
#include <limits>
#include <string>

#include "closed_loop.hpp"
#include "omni/controller/controller.hpp"
#include "omni/msg/schema.hpp"

namespace omni::controller::test {

struct Harness {
  explicit Harness(ControllerConfig config = {}, std::uint32_t source_id = 0, bool lockstep = false)
      : ctl(x500(), config, msg::schema_hash(), source_id, lockstep) {
    hal.ready = true;
    hal.link_ok = true;
    hal.on_ground = true;
    hal.battery_remaining = 0.9;
    state.status = msg::ESTIMATE_OK;
    state.attitude_wxyz[0] = 1.0;
    state.hdr.clock_id = 7;
    hal.hdr.clock_id = 7;  // the HAL's clock, which the states are on
    step();
    ctl.on_hal_status(hal);
  }

  // n states of 1 ms; the hal_status is re-sent every 100 ms, as the HAL does.
  const ControllerOutputs& step(int n = 1) {
    const ControllerOutputs* out = nullptr;
    for (int i = 0; i < n; ++i) {
      state.hdr.stamp_ns += 1'000'000;
      state.hdr.origin_ns = state.hdr.stamp_ns;
      ++state.hdr.seq;
      out = &feed(state);
      if (send_hal && state.hdr.stamp_ns % 100'000'000 == 0) {
        hal.hdr.stamp_ns = state.hdr.stamp_ns;
        ctl.on_hal_status(hal);
      }
    }
    return *out;
  }
  void seconds(double s) { step(static_cast<int>(s * 1000.0)); }
  // One state as the service hands it over: its source judged first.
  const ControllerOutputs& feed(const msg::VehicleState& s) {
    return ctl.follows(s) ? ctl.on_state(s, nullptr) : ctl.on_other_source(s);
  }
  // A HAL on a new clock, the old one silent: its statuses, 100 ms apart from `s`'s stamp, as the
  // HAL sends them, until one is followed (Controller::kHalTakeoverStatuses and
  // kHalTakeoverSpanNs). True once followed; `s` is then the last one sent. First, as the
  // estimator does once it has followed the new HAL's imu, a state on its clock (refused while
  // armed, until the status is followed).
  bool take_over(msg::HalStatus& s) {
    state.hdr.clock_id = s.hdr.clock_id;
    const bool sending = send_hal;
    send_hal = false;
    bool taken = false;
    for (int i = 0; i < 10 && !taken; ++i) {
      step(i == 0 ? 1 : 100);
      s.hdr.stamp_ns = state.hdr.stamp_ns;
      taken = ctl.on_hal_status(s);
    }
    send_hal = sending;
    return taken;
  }
  // One state 1 ms after the last, refused for its NaN position.
  const ControllerOutputs& bad_step() {
    state.hdr.stamp_ns += 1'000'000;
    state.hdr.origin_ns = state.hdr.stamp_ns;
    ++state.hdr.seq;
    msg::VehicleState bad = state;
    bad.position_ned_m[0] = std::numeric_limits<double>::quiet_NaN();
    return ctl.on_state(bad, nullptr);
  }

  std::uint8_t command(std::uint8_t kind, double p0 = 0.0, const std::string& text = "") {
    msg::Command c;
    c.kind = kind;
    c.command_id = ++id;
    c.param[0] = p0;
    c.text.assign(text);
    const std::uint8_t result = ctl.judge(c, reason);
    // The HAL arms with the controller, and says so in its next status.
    if (kind == msg::CMD_ARM && result == msg::ACK_ACCEPTED && hal_follows_arm) hal.armed = true;
    return result;
  }
  std::string why() const { return reason ? reason : ""; }

  void set_z(double z) { state.position_ned_m[2] = z; }
  void fly_to_hold() {
    ASSERT_EQ(command(msg::CMD_ARM), msg::ACK_ACCEPTED) << why();
    ASSERT_EQ(command(msg::CMD_TAKEOFF, 1.5), msg::ACK_ACCEPTED) << why();
    hal.on_ground = false;
    ctl.on_hal_status(hal);
    set_z(-1.5);
    seconds(8.0);
    ASSERT_EQ(ctl.flight_mode(), msg::FLIGHT_HOLD);
  }

  Controller ctl;
  msg::HalStatus hal{};
  msg::VehicleState state{};
  bool send_hal = true;
  bool hal_follows_arm = true;
  const char* reason = nullptr;
  std::uint64_t id = 0;
};

inline std::string mission_path(const char* name) {
  return std::string(OMNI_SOURCE_DIR) + "/deploy/missions/" + name;
}

}  // namespace omni::controller::test

#endif
