#ifndef OMNI_TESTS_LAUNCH_LAUNCH_FIXTURE_HPP
#define OMNI_TESTS_LAUNCH_LAUNCH_FIXTURE_HPP

#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "domain_lease.hpp"
#include "process.hpp"
#include "wait.hpp"

namespace omni::test {

inline const std::string kLaunch = OMNI_BIN_LAUNCH;
inline const std::string kOmnictlBin = OMNI_BIN_OMNICTL;
inline const std::string kSimGraph = std::string(OMNI_SOURCE_DIR) + "/deploy/graphs/sim.yaml";

// A file under /tmp that goes away with the test.
class TempFile {
 public:
  explicit TempFile(const std::string& contents = "", const std::string& suffix = ".yaml") {
    char tmpl[] = "/tmp/omni-launch-test-XXXXXX";
    const int fd = ::mkstemp(tmpl);
    ::close(fd);
    ::unlink(tmpl);
    path_ = std::string(tmpl) + suffix;
    if (!contents.empty()) std::ofstream(path_) << contents;
  }
  ~TempFile() {
    std::remove(path_.c_str());
    std::remove((path_ + ".tmp").c_str());
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Alive and not a zombie waiting for a reaper that may never come.
inline bool pid_alive(pid_t pid) {
  if (::kill(pid, 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(stat, line);
  const auto close = line.rfind(')');
  return close == std::string::npos || close + 2 >= line.size() || line[close + 2] != 'Z';
}

// omni-launch on this test's own domain, with a ready file to learn the pids.
class Launch {
 public:
  Launch(const std::string& graph, std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{
        kLaunch, graph, "--domain", std::to_string(test_domain()), "--ready-file", ready_.path()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    process_ = std::make_unique<Process>(std::move(argv));
  }
  Process& process() { return *process_; }
  std::string output() const { return process_->output(); }

  std::map<std::string, pid_t> pids() const {
    std::map<std::string, pid_t> out;
    std::ifstream in(ready_.path());
    std::string name;
    pid_t pid = 0;
    while (in >> name >> pid) out[name] = pid;
    return out;
  }
  bool wait_ready(std::size_t services, std::chrono::milliseconds timeout) {
    return wait_until([&] { return pids().size() == services || !process_->running(); }, timeout) &&
           pids().size() == services;
  }

 private:
  TempFile ready_{"", ".ready"};
  std::unique_ptr<Process> process_;
};

}  // namespace omni::test

#endif
