#include "omni/launch/service_check.hpp"

#include <filesystem>

#include "omni/launch/child_process.hpp"
#include "omni/launch/service_environment.hpp"
#include "omni/launch/start_order.hpp"

namespace omni::launch {

std::vector<ServiceCheck> check_services(const GraphSpec& graph,
                                         const std::vector<ServiceBinary>& binaries,
                                         std::chrono::milliseconds timeout_each) {
  std::vector<ServiceCheck> checks;
  for (const auto i : start_order(graph)) {
    const ServiceSpec& spec = graph.services[i];
    ServiceCheck c;
    c.service = spec.name;
    if (!binaries[i].found()) {
      c.supported = true;
      c.output = binaries[i].error + "\n";
      checks.push_back(std::move(c));
      continue;
    }
    SpawnRequest req;
    req.path = binaries[i].path;
    // Only omnirotor's own binaries are run at all: another (MicroXRCEAgent, a wrapper script)
    // might start for real on --help.
    if (!std::filesystem::path(req.path).filename().string().starts_with("omni-")) {
      checks.push_back(std::move(c));
      continue;
    }
    req.env = service_environment(graph, spec, 0);
    req.argv = {req.path, "--help"};
    const FinishedChild help = run_child_to_end(req, timeout_each);
    if (help.timed_out || help.status.failed()) {
      // It cannot even show its help (a missing library, a crash): it would not start either.
      c.supported = true;
      c.output = (help.timed_out ? "--help: no answer\n" : "--help failed\n") + help.output;
      checks.push_back(std::move(c));
      continue;
    }
    c.supported = help.output.find("--check ") != std::string::npos ||
                  help.output.find("--check\n") != std::string::npos;
    if (c.supported) {
      req.argv = {req.path};
      req.argv.insert(req.argv.end(), spec.args.begin(), spec.args.end());
      req.argv.push_back("--check");
      const FinishedChild run = run_child_to_end(req, timeout_each);
      c.passed = !run.timed_out && !run.status.failed();
      c.output = run.timed_out ? "no answer within " + std::to_string(timeout_each.count()) +
                                     " ms\n" + run.output
                               : run.output;
    }
    checks.push_back(std::move(c));
  }
  return checks;
}

}  // namespace omni::launch
