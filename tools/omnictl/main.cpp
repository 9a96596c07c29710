// omnictl: the operator's view of and handle on the graph.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>

#include "omni/bus/node.hpp"
#include "omni/bus/signals.hpp"
#include "omni/bus/topics.hpp"
#include "omni/ctl/graph_status.hpp"
#include "omni/msg/schema.hpp"
#include "omni/runtime/common_flags.hpp"
#include "omni/runtime/logging.hpp"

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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    omni::runtime::init_logging("omnictl", common.log_level.empty() ? "warn" : common.log_level);
    const auto options = omni::runtime::resolve_node_options(common);
    omni::bus::install_shutdown_handlers();
    if (*status_cmd) return run_status(options, status);
  } catch (const std::exception& e) {
    std::cerr << "omnictl: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
