#ifndef OMNI_TESTS_INTEGRATION_GRAPH_FIXTURE_HPP
#define OMNI_TESTS_INTEGRATION_GRAPH_FIXTURE_HPP

#include <memory>
#include <string>
#include <vector>

#include "domain_lease.hpp"
#include "process.hpp"

namespace omni::test {

// Binaries under test, located by CMake.
inline const std::string kEstimator = OMNI_BIN_ESTIMATOR;
inline const std::string kController = OMNI_BIN_CONTROLLER;
inline const std::string kAllocator = OMNI_BIN_ALLOCATOR;
inline const std::string kAllocatorDrift = OMNI_BIN_ALLOCATOR_DRIFT;
inline const std::string kHalSim = OMNI_BIN_HAL_SIM;
inline const std::string kOmnictl = OMNI_BIN_OMNICTL;

// Starts service processes on this test's own DDS domain.
class Graph {
 public:
  Process& start(const std::string& binary, const std::string& dds,
                 std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{binary, "--domain", std::to_string(test_domain()), "--dds", dds};
    argv.insert(argv.end(), extra.begin(), extra.end());
    processes_.push_back(std::make_unique<Process>(std::move(argv)));
    return *processes_.back();
  }
  void start_four(const std::string& dds) {
    for (const auto* b : {&kHalSim, &kEstimator, &kController, &kAllocator}) start(*b, dds);
  }
  RunResult omnictl(std::vector<std::string> args, const std::string& dds = "fastdds") {
    std::vector<std::string> argv{kOmnictl, "--domain", std::to_string(test_domain()), "--dds",
                                  dds};
    argv.insert(argv.end(), args.begin(), args.end());
    return run(std::move(argv), std::chrono::seconds(60));
  }
  std::vector<std::unique_ptr<Process>>& processes() { return processes_; }
  std::string logs() const {
    std::string all;
    for (const auto& p : processes_)
      all += "---- pid " + std::to_string(p->pid()) + "\n" + p->output();
    return all;
  }

 private:
  std::vector<std::unique_ptr<Process>> processes_;
};

}  // namespace omni::test

#endif
