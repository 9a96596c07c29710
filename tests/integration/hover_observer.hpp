#ifndef OMNI_TESTS_INTEGRATION_HOVER_OBSERVER_HPP
#define OMNI_TESTS_INTEGRATION_HOVER_OBSERVER_HPP

// A test's own view of a real-time sim graph that it flies to a hover: the topics it judges by
// (health, hal_status, controller_status, ground_truth, acks) and a way to command it.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/runtime/command_ack.hpp"
#include "wait.hpp"

namespace omni::test {

using namespace std::chrono_literals;

inline const char* const kServices[] = {"estimator", "controller", "allocator", "hal-sim"};

class Observer {
 public:
  explicit Observer(int domain)
      : node_("crash-test", options(domain)), command_(node_.publish(bus::topics::command)) {
    node_.subscribe(bus::topics::health,
                    [this](const msg::Health& h) { health_[std::string(h.service.view())] = h; });
    node_.subscribe(bus::topics::hal_status, [this](const msg::HalStatus& s) {
      if (followed_clock_ != 0 && s.hdr.clock_id != followed_clock_) {
        other_hal_ = s;
        return;
      }
      hal_ = s;
      if (s.failsafe == msg::FAILSAFE_FALLBACK_LAND && fallback_stamp_ns_ == 0)
        fallback_stamp_ns_ = s.hdr.stamp_ns;
    });
    node_.subscribe(bus::topics::controller_status, [this](const msg::ControllerStatus& s) {
      controller_ = s;
      if (watch_truth_ && s.flight_mode != msg::FLIGHT_HOLD) left_hold_ = true;
    });
    node_.subscribe(bus::topics::command_ack,
                    [this](const msg::CommandAck& a) { acks_[a.command_id].push_back(a); });
    truth_sub_ = node_.subscribe(bus::topics::ground_truth, [this](const msg::GroundTruth& t) {
      if (!watch_truth_ || (followed_clock_ != 0 && t.hdr.clock_id != followed_clock_)) return;
      lowest_m_ = std::min(lowest_m_, -t.position_ned_m[2]);
      if (t.on_ground) return;
      fastest_descent_ = std::max(fastest_descent_, t.velocity_ned_m_s[2]);
      // Tilt of the body z axis from the vertical, from the quaternion's x and y parts.
      const double x = t.attitude_wxyz[1], y = t.attitude_wxyz[2];
      max_tilt_deg_ = std::max(max_tilt_deg_, std::acos(1.0 - 2.0 * (x * x + y * y)) * 180 / M_PI);
    });
  }

  static bus::NodeOptions options(int domain) {
    bus::NodeOptions o;
    o.domain = domain;
    return o;
  }

  template <class Pred>
  bool until(Pred done, std::chrono::milliseconds timeout) {
    return spin_until(done, timeout, node_);
  }

  // hal-sim's own stalls so far (its health detail says "stalled N ms"): a trip after a dead
  // pipeline comes that much later, as the watchdog does not hold them against it.
  double hal_stalled_ms() const {
    const auto it = health_.find("hal-sim");
    if (it == health_.end()) return 0.0;
    const std::string_view d = it->second.detail.view();
    const auto at = d.find("stalled ");
    return at == std::string_view::npos ? 0.0 : std::atof(std::string(d.substr(at + 8)).c_str());
  }

  bool healthy(const std::string& service) const {
    const auto it = health_.find(service);
    return it != health_.end() && it->second.state == msg::SERVICE_OK;
  }
  bool all_healthy() const {
    for (const char* s : kServices)
      if (!healthy(s)) return false;
    return true;
  }
  // The landing is judged on ground_truth, a stream that keeps nothing for a late reader.
  bool watching_truth() const { return truth_sub_.matched() > 0; }

  // Sends, under a new id each time, until every one of `from` has accepted it.
  bool command(std::uint8_t kind, const std::string& target, std::vector<std::string> from,
               double p0 = 0.0) {
    return say_until_answered(
        [&] { command_.write(runtime::make_command(++id_, "crash-test", target, kind, p0)); },
        [&] { return accepted_by_all(acks_[id_], from); },
        [&](auto pred, std::chrono::milliseconds each) { return until(pred, each); }, 500ms, 20s);
  }

  // What `responder` answers a command, sent under a new id each time until it answers at all.
  std::optional<msg::CommandAck> answer_of(std::uint8_t kind, const std::string& target,
                                           const std::string& responder) {
    std::optional<msg::CommandAck> got;
    say_until_answered(
        [&] { command_.write(runtime::make_command(++id_, "crash-test", target, kind, 0.0)); },
        [&] {
          for (const auto& a : acks_[id_]) {
            if (a.responder.view() == responder) got = a;
          }
          return got.has_value();
        },
        [&](auto pred, std::chrono::milliseconds each) { return until(pred, each); }, 500ms, 20s);
    return got;
  }

  // hal-sim counts a loop for each actuator_command it hears. "Healthy" says each service is up,
  // not that the pipeline's writers have matched the HAL yet; an arm before they have is
  // refused by the HAL ("no recent actuator_command"), and the controller's taken back.
  bool pipeline_answers_the_hal() const {
    const auto it = health_.find("hal-sim");
    return it != health_.end() && it->second.loop_rate_hz > 100.0;
  }

  // The graph up (every service healthy, ground_truth matched), then taken off, and a second of
  // steady hover: the state the hover tests start their fault from.
  bool hover() {
    if (!until([&] { return all_healthy() && watching_truth(); }, 60s) || !take_off()) return false;
    until([] { return false; }, 1s);
    return true;
  }

  bool take_off() {
    return until([&] { return pipeline_answers_the_hal(); }, 20s) &&
           command(msg::CMD_ARM, "", {"controller", "hal-sim"}) &&
           command(msg::CMD_TAKEOFF, "controller", {"controller"}, 1.5) &&
           until([&] { return controller_.flight_mode == msg::FLIGHT_HOLD; }, 30s);
  }

  std::map<std::string, msg::Health> health_;
  msg::HalStatus hal_{};
  msg::ControllerStatus controller_{};
  std::uint64_t fallback_stamp_ns_ = 0;
  bool watch_truth_ = false;
  double fastest_descent_ = 0.0;
  double max_tilt_deg_ = 0.0;
  double lowest_m_ = 1e9;   // height of the watched vehicle, on the ground included
  bool left_hold_ = false;  // the controller said another flight mode while watched
  // Non-zero: hal_status and ground_truth of this clock only; another HAL's go to other_hal_.
  std::uint32_t followed_clock_ = 0;
  msg::HalStatus other_hal_{};

 private:
  bus::Node node_;
  bus::Publisher<msg::Command> command_;
  bus::Subscription truth_sub_;
  std::map<std::uint64_t, std::vector<msg::CommandAck>> acks_;
  std::uint64_t id_ = 0;
};

}  // namespace omni::test

#endif  // OMNI_TESTS_INTEGRATION_HOVER_OBSERVER_HPP
