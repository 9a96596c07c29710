// omnictl: the operator's view of and handle on the graph.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "omni/bus/node.hpp"
#include "omni/bus/signals.hpp"
#include "omni/bus/topics.hpp"
#include "omni/ctl/actuator_test.hpp"
#include "omni/ctl/command_delivery.hpp"
#include "omni/ctl/command_verbs.hpp"
#include "omni/ctl/graph_status.hpp"
#include "omni/msg/schema.hpp"
#include "omni/msg/service_names.hpp"
#include "omni/runtime/common_flags.hpp"
#include "omni/runtime/logging.hpp"
#include "omni/runtime/monotonic_clock.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// Exit codes of `omnictl status`, for scripts and tests.
constexpr int kAllHealthy = 0;
constexpr int kNotHealthy = 1;
constexpr int kSchemaMismatch = 3;

struct StatusFlags {
  bool once = false;
  int expect = 0;
  double timeout_s = 10.0;
  double listen_s = 2.0;
};

int run_status(const omni::bus::NodeOptions& options, const StatusFlags& flags) {
  using namespace omni;
  bus::Node node("omnictl", options);
  ctl::GraphStatus graph(msg::schema_hash());
  node.subscribe(bus::topics::health,
                 [&](const msg::Health& h) { graph.on_health(h, Clock::now()); });
  const auto start = Clock::now();
  const bool tty = ::isatty(STDOUT_FILENO) != 0;

  auto verdict = [&](Clock::time_point now) {
    if (graph.schema_mismatch(now)) return kSchemaMismatch;
    const auto rows = graph.rows(now);
    bool all = !rows.empty();
    for (const auto& r : rows) all = all && (r.healthy || !r.fresh);
    return all && graph.healthy_count(now) >= flags.expect ? kAllHealthy : kNotHealthy;
  };

  if (flags.once || flags.expect > 0) {
    const auto limit =
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                    flags.expect > 0 ? flags.timeout_s : flags.listen_s));
    while (Clock::now() < limit && node.spin_once(std::chrono::milliseconds(50))) {
      // With --expect, stop as soon as enough services are healthy; give
      // late health messages a moment so the table is complete.
      if (flags.expect > 0 && graph.healthy_count(Clock::now()) >= flags.expect) {
        const auto settle = Clock::now() + std::chrono::milliseconds(300);
        while (Clock::now() < settle) node.spin_once(std::chrono::milliseconds(50));
        break;
      }
    }
    const auto now = Clock::now();
    std::cout << ctl::format_table(graph.rows(now), graph.own_schema_hash()) << std::flush;
    const int rc = verdict(now);
    if (rc == kNotHealthy && flags.expect > 0) {
      std::cout << "expected " << flags.expect << " healthy services, saw "
                << graph.healthy_count(now) << "\n";
    }
    return rc;
  }

  node.executor().add_timer(std::chrono::seconds(1), [&] {
    if (tty) std::cout << "\x1b[H\x1b[2J";
    std::cout << ctl::format_table(graph.rows(Clock::now()), graph.own_schema_hash())
              << (tty ? "" : "\n") << std::flush;
  });
  node.spin();
  return verdict(Clock::now());
}

struct VerbFlags {
  std::vector<std::string> args;
  double timeout_s = 5.0;
};

// Sends one command once the graph can hear it, then says it again and collects the acks as
// ctl::CommandDelivery decides.
int deliver(omni::bus::Node& node, omni::ctl::CommandRequest req, double timeout_s) {
  using namespace omni;
  std::optional<ctl::CommandDelivery> delivery;
  ctl::CommandIds heard_before;
  auto ack_sub = node.subscribe(bus::topics::command_ack, [&](const msg::CommandAck& a) {
    if (delivery) delivery->on_ack(a);
  });
  // Another terminal's command stops this one's re-sends (CommandDelivery::overtaken).
  auto command_sub = node.subscribe(bus::topics::command, [&](const msg::Command& c) {
    if (delivery) {
      delivery->on_command(c, Clock::now());
    } else if (ctl::CommandDelivery::overtakes(c.kind)) {
      heard_before.add(c.command_id);
    }
  });
  auto pub = node.publish(bus::topics::command);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  // Reliable delivery needs the endpoints matched first.
  while (Clock::now() < deadline && (pub.matched() == 0 || ack_sub.matched() == 0) &&
         node.spin_once(std::chrono::milliseconds(20))) {
  }
  if (pub.matched() == 0) {
    std::cout << "no service listens to command\n";
    return ctl::kNoAnswer;
  }
  // Give the other readers (HAL, allocator) a moment to match too.
  const auto settle = std::min(deadline, Clock::now() + std::chrono::milliseconds(300));
  while (Clock::now() < settle && node.spin_once(std::chrono::milliseconds(20))) {
  }
  req.command.hdr.stamp_ns = runtime::monotonic_ns();
  req.command.hdr.origin_ns = req.command.hdr.stamp_ns;
  req.command.hdr.seq = 1;
  pub.write(req.command);
  delivery.emplace(req, Clock::now(), deadline);
  for (const std::uint64_t id : heard_before.ids()) delivery->older(id);
  while (node.spin_once(std::chrono::milliseconds(20))) {
    const auto now = Clock::now();
    if (delivery->resend_due(now)) {
      ++req.command.hdr.seq;  // the count of writes, for another omnictl (on_command)
      pub.write(req.command);
    }
    if (delivery->finished(now)) break;
  }
  std::cout << delivery->report() << std::flush;
  const int code = delivery->exit_code();
  if (delivery->take_back_arm()) {
    std::cout << "the arm did not go through: disarming, as the HAL may have armed alone\n";
    if (deliver(node, ctl::make_request("disarm", {}, req.command.command_id + 1), 3.0) !=
        ctl::kAccepted) {
      std::cout << "the HAL may still be armed: run omnictl disarm\n";
    }
  }
  return code;
}

// A verb's command, to the graph.
int run_command(const omni::bus::NodeOptions& options, const std::string& verb,
                const VerbFlags& flags) {
  using namespace omni;
  const std::uint64_t id = (static_cast<std::uint64_t>(::getpid()) << 32) ^ runtime::monotonic_ns();
  ctl::CommandRequest req;
  try {
    req = ctl::make_request(verb, flags.args, id);
  } catch (const std::invalid_argument& e) {
    std::cerr << "omnictl: " << e.what() << "\n";
    return ctl::kBadArguments;
  }
  bus::Node node("omnictl", options);
  return deliver(node, req, flags.timeout_s);
}

// Props-off actuator test: the HAL's status first (refused while armed), then the command.
int run_actuator_test(const omni::bus::NodeOptions& options, const omni::ctl::ActuatorTestArgs& a,
                      double timeout_s) {
  using namespace omni;
  const std::uint64_t id = (static_cast<std::uint64_t>(::getpid()) << 32) ^ runtime::monotonic_ns();
  try {
    (void)ctl::make_actuator_test(a, "hal", id);  // bad arguments before any DDS
  } catch (const std::invalid_argument& e) {
    std::cerr << "omnictl: " << e.what() << "\n";
    return ctl::kBadArguments;
  }
  bus::Node node("omnictl", options);
  std::optional<msg::HalStatus> hal;
  auto status_sub = node.subscribe(bus::topics::hal_status, [&](const msg::HalStatus& s) {
    if (ctl::may_be_hal(s, a.hal)) hal = s;
  });
  // hal_status is transient-local and comes at 10 Hz: a second is plenty once matched.
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  while (Clock::now() < deadline && !hal && node.spin_once(std::chrono::milliseconds(20))) {
  }
  if (!hal) {
    std::cout << "no HAL" << (a.hal.empty() ? "" : " " + a.hal) << " heard on hal_status\n";
    return ctl::kNoAnswer;
  }
  // The newest status decides, not the first one matched.
  const auto settle = std::min(deadline, Clock::now() + std::chrono::milliseconds(200));
  while (Clock::now() < settle && node.spin_once(std::chrono::milliseconds(20))) {
  }
  // A HAL still coming up is given until the timeout: hal-px4 is ready only once PX4 has heard a
  // second of its heartbeat, after its start or a PX4 reboot. One without a link (no PX4, or
  // refused for good) is not coming up.
  while (Clock::now() < deadline && !hal->armed && !hal->ready && hal->link_ok &&
         node.spin_once(std::chrono::milliseconds(20))) {
  }
  if (const auto why = ctl::actuator_test_refusal(*hal)) {
    std::cout << "refused: " << *why << "\n";
    return ctl::kRefused;
  }
  const ctl::CommandRequest req =
      ctl::make_actuator_test(a, a.hal.empty() ? ctl::hal_name(*hal) : a.hal, id);
  const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
  return deliver(node, req, std::max(left, 1.0));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("omnirotor operator CLI", "omnictl");
  omni::runtime::CommonFlags common;
  omni::runtime::add_common_flags(app, common);
  app.require_subcommand(1);

  StatusFlags status;
  auto* status_cmd = app.add_subcommand("status", "Live table of the graph's services");
  status_cmd->add_flag("--once", status.once, "Listen for --listen seconds, print once, exit");
  status_cmd->add_option("--listen", status.listen_s, "Seconds to listen with --once")
      ->check(CLI::PositiveNumber);
  status_cmd
      ->add_option("--expect", status.expect,
                   "Wait until this many services are healthy (exit 0), or --timeout")
      ->check(CLI::NonNegativeNumber);
  status_cmd->add_option("--timeout", status.timeout_s, "Seconds to wait with --expect")
      ->check(CLI::PositiveNumber);
  status_cmd->footer(
      "Exit status: 0 all heard services healthy, 1 not (or fewer than --expect), 3 schema "
      "mismatch.");

  struct Verb {
    const char* name;
    const char* help;
    const char* args;
  };
  const Verb verbs[] = {
      {"arm", "Arm (controller and HAL)", ""},
      {"disarm", "Disarm (on the ground)", ""},
      {"takeoff", "Take off to HEIGHT_M above the take-off point (default: controller file)",
       "HEIGHT_M"},
      {"land", "Land and disarm at touchdown", ""},
      {"hold", "Hold the current position", ""},
      {"mission", "Fly the mission FILE (deploy/missions/*.yaml) from hold", "FILE"},
      {"mode", "Control mode: omni or conventional", "MODE"},
      {"allocator", "Switch the allocator to NAME", "NAME"},
      {"kill", "Motors off at once, wherever the vehicle is", ""},
      {"param", "Set the controller parameter NAME to VALUE", "NAME VALUE"},
  };
  VerbFlags verb_flags;
  std::vector<std::pair<std::string, CLI::App*>> verb_cmds;
  for (const auto& v : verbs) {
    auto* cmd = app.add_subcommand(v.name, v.help);
    if (v.args[0] != '\0') cmd->add_option("args", verb_flags.args, v.args);
    cmd->add_option("--timeout", verb_flags.timeout_s, "Seconds to wait for the acks")
        ->check(CLI::PositiveNumber);
    cmd->footer(
        "Exit status: 0 accepted by the primary responder (the controller; the allocator for "
        "`allocator`), and for arm, disarm and kill by a HAL too, and refused by nobody; 1 "
        "refused, 2 bad arguments, 4 no answer in time.");
    verb_cmds.emplace_back(v.name, cmd);
  }

  omni::ctl::ActuatorTestArgs actuator_test;
  double actuator_test_timeout_s = 5.0;
  auto* actuator_cmd = app.add_subcommand(
      "actuator-test",
      "Props off: run one motor (thrust fraction 0..1) or move one servo (tilt, deg) of the "
      "vehicle file, disarmed, in PX4's actuator-test style");
  actuator_cmd->add_flag("--props-off", actuator_test.props_off,
                         "Confirm the propellers are off (required)");
  actuator_cmd->add_option("args", actuator_test.args, "motor|servo INDEX VALUE")->expected(3);
  actuator_cmd->add_option("--duration", actuator_test.duration_s, "Seconds, at most 3 (PX4's cap)")
      ->capture_default_str();
  actuator_cmd
      ->add_option("--hal", actuator_test.hal,
                   "The HAL's service name: hal-sim, hal-px4, or one given by its --name "
                   "(default: the one heard)")
      ->check(CLI::Validator([](const std::string& v) { return omni::msg::hal_name_problem(v); },
                             "HAL"));
  actuator_cmd->add_option("--timeout", actuator_test_timeout_s, "Seconds to wait for the HAL")
      ->check(CLI::PositiveNumber);
  actuator_cmd->footer(
      "Exit status: 0 accepted by the HAL, 1 refused (armed, not ready, out of range), 2 bad "
      "arguments or no --props-off, 4 no HAL or no answer in time.");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes (105, 106, ...) are not the status every footer promises for bad
    // arguments; --help is a parse "error" that exits 0.
    return app.exit(e) == 0 ? 0 : omni::ctl::kBadArguments;
  }
  try {
    omni::runtime::init_logging("omnictl", common.log_level.empty() ? "warn" : common.log_level);
    const auto options = omni::runtime::resolve_node_options(common);
    omni::bus::install_shutdown_handlers();
    if (*status_cmd) return run_status(options, status);
    if (*actuator_cmd) return run_actuator_test(options, actuator_test, actuator_test_timeout_s);
    for (const auto& [name, cmd] : verb_cmds)
      if (*cmd) return run_command(options, name, verb_flags);
  } catch (const std::exception& e) {
    std::cerr << "omnictl: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
