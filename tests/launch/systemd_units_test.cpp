// The companion deployment: the systemd units say what docs/companion.md
// promises (checked key by key, and by systemd-analyze verify where it is
// installed), and install-companion.sh is idempotent and keeps local edits.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "process.hpp"

namespace omni::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const fs::path kDeploy = fs::path(OMNI_SOURCE_DIR) / "deploy";

// section -> key -> values (a key may repeat, as systemd allows).
using Unit = std::map<std::string, std::multimap<std::string, std::string>>;

Unit parse_unit(const fs::path& file) {
  Unit unit;
  std::ifstream in(file);
  EXPECT_TRUE(in.good()) << file;
  std::string line;
  std::string section;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#' || line[0] == ';') continue;
    if (line.front() == '[') {
      EXPECT_EQ(line.back(), ']') << file << ":" << n;
      section = line.substr(1, line.size() - 2);
      continue;
    }
    const auto eq = line.find('=');
    EXPECT_NE(eq, std::string::npos) << file << ":" << n << ": not KEY=VALUE: " << line;
    EXPECT_FALSE(section.empty()) << file << ":" << n << ": key outside a section";
    if (eq == std::string::npos) continue;
    unit[section].emplace(line.substr(0, eq), line.substr(eq + 1));
  }
  return unit;
}

// The keys these units may use; a typo would be ignored by systemd at run
// time, so it fails here.
const std::map<std::string, std::set<std::string>> kKnownKeys{
    {"Unit",
     {"Description", "Documentation", "PartOf", "After", "Before", "Wants", "Requires", "BindsTo",
      "StartLimitIntervalSec", "StartLimitBurst"}},
    {"Service",
     {"Type",
      "User",
      "Group",
      "SupplementaryGroups",
      "EnvironmentFile",
      "Environment",
      "ExecStart",
      "Restart",
      "RestartSec",
      "KillMode",
      "KillSignal",
      "TimeoutStopSec",
      "LimitRTPRIO",
      "LimitMEMLOCK",
      "LimitNOFILE",
      "CPUWeight",
      "CPUAffinity",
      "Nice",
      "MemoryMax",
      "TasksMax",
      "NoNewPrivileges",
      "ProtectSystem",
      "ProtectHome",
      "PrivateTmp",
      "StateDirectory",
      "SyslogIdentifier"}},
    {"Install", {"WantedBy"}}};

std::vector<fs::path> unit_files() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(kDeploy / "systemd")) {
    if (e.is_regular_file()) out.push_back(e.path());
  }
  return out;
}

std::string value(const Unit& u, const std::string& section, const std::string& key) {
  const auto s = u.find(section);
  if (s == u.end()) return {};
  const auto k = s->second.find(key);
  return k == s->second.end() ? std::string() : k->second;
}

std::vector<std::string> words(const Unit& u, const std::string& section, const std::string& key) {
  std::vector<std::string> out;
  const auto s = u.find(section);
  if (s == u.end()) return out;
  const auto [lo, hi] = s->second.equal_range(key);
  for (auto it = lo; it != hi; ++it) {
    std::istringstream in(it->second);
    std::string w;
    while (in >> w) out.push_back(w);
  }
  return out;
}

TEST(SystemdUnits, EveryKeyIsOneSystemdKnows) {
  const auto files = unit_files();
  ASSERT_GE(files.size(), 4u);
  for (const auto& f : files) {
    for (const auto& [section, keys] : parse_unit(f)) {
      ASSERT_TRUE(kKnownKeys.contains(section)) << f << ": section [" << section << "]";
      for (const auto& [key, v] : keys) {
        EXPECT_TRUE(kKnownKeys.at(section).contains(key)) << f << ": [" << section << "] " << key;
      }
    }
  }
}

TEST(SystemdUnits, TheTemplateRunsTheInstanceBinaryWithPolicyLimitsAndEnvironment) {
  const Unit u = parse_unit(kDeploy / "systemd" / "omni@.service");
  EXPECT_EQ(value(u, "Service", "ExecStart"), "/usr/local/bin/omni-%i $OMNI_ARGS");
  EXPECT_EQ(value(u, "Service", "Restart"), "always");
  EXPECT_FALSE(value(u, "Service", "RestartSec").empty());
  EXPECT_FALSE(value(u, "Unit", "StartLimitBurst").empty());
  for (const char* limit : {"LimitRTPRIO", "LimitMEMLOCK", "MemoryMax", "TasksMax", "CPUWeight"}) {
    EXPECT_FALSE(value(u, "Service", limit).empty()) << limit;
  }
  EXPECT_EQ(words(u, "Service", "EnvironmentFile"),
            (std::vector<std::string>{"/etc/omnirotor/omni.env", "-/etc/omnirotor/%i.env"}));
  EXPECT_EQ(value(u, "Unit", "PartOf"), "omni.target");
}

TEST(SystemdUnits, TheTargetWantsEveryCompanionServiceAndEachHasAnEnvironmentFile) {
  const Unit t = parse_unit(kDeploy / "systemd" / "omni.target");
  const auto wants = words(t, "Unit", "Wants");
  for (const char* name : {"estimator", "controller", "allocator", "hal-px4"}) {
    const std::string unit = std::string("omni@") + name + ".service";
    EXPECT_NE(std::find(wants.begin(), wants.end(), unit), wants.end()) << unit;
    EXPECT_TRUE(fs::exists(kDeploy / "env" / (std::string(name) + ".env"))) << name;
  }
  EXPECT_NE(std::find(wants.begin(), wants.end(), "omni-xrce-agent.service"), wants.end());
  EXPECT_TRUE(fs::exists(kDeploy / "env" / "xrce-agent.env"));
  EXPECT_EQ(value(t, "Install", "WantedBy"), "multi-user.target");
  // The HAL starts last, as in companion.yaml.
  const Unit order = parse_unit(kDeploy / "systemd" / "omni@hal-px4.service.d" / "order.conf");
  const auto after = words(order, "Unit", "After");
  for (const char* dep : {"omni-xrce-agent.service", "omni@estimator.service",
                          "omni@controller.service", "omni@allocator.service"}) {
    EXPECT_NE(std::find(after.begin(), after.end(), dep), after.end()) << dep;
  }
}

TEST(SystemdUnits, EnvironmentFilesHoldValidSettings) {
  for (const auto& e : fs::directory_iterator(kDeploy / "env")) {
    std::ifstream in(e.path());
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      const auto eq = line.find('=');
      ASSERT_NE(eq, std::string::npos) << e.path() << ": " << line;
      const std::string key = line.substr(0, eq);
      const std::string v = line.substr(eq + 1);
      EXPECT_EQ(key.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZ_0123456789"), std::string::npos)
          << e.path() << ": " << key;
      if (key == "OMNI_DDS") {
        EXPECT_TRUE(v == "fastdds" || v == "cyclonedds") << v;
      } else if (key == "OMNI_QOS_PROFILE") {
        EXPECT_TRUE(v == "realtime" || v == "lockstep") << v;
      } else if (key == "OMNI_DOMAIN") {
        EXPECT_TRUE(std::stoi(v) >= 0 && std::stoi(v) <= 232) << v;
      }
    }
  }
}

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/omni-companion-XXXXXX";
    path_ = ::mkdtemp(tmpl);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

RunResult install(const TempDir& d, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv{"/bin/bash",     (kDeploy / "install-companion.sh").string(),
                                "--no-binaries", "--no-systemctl",
                                "--prefix",      (d.path() / "prefix").string(),
                                "--sysconfdir",  (d.path() / "etc").string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return run(std::move(argv), 60s);
}

TEST(InstallCompanion, IsIdempotentAndKeepsALocallyEditedEnvironmentFile) {
  TempDir d;
  const RunResult first = install(d);
  ASSERT_EQ(first.exit_code.value_or(-1), 0) << first.output;
  const fs::path units = d.path() / "etc" / "systemd" / "system";
  EXPECT_TRUE(fs::exists(units / "omni@.service"));
  EXPECT_TRUE(fs::exists(units / "omni.target"));
  EXPECT_TRUE(fs::exists(units / "omni@hal-px4.service.d" / "order.conf"));
  std::ifstream sysctl_conf(d.path() / "etc" / "sysctl.d" / "60-omnirotor.conf");
  const std::string sysctl_text((std::istreambuf_iterator<char>(sysctl_conf)), {});
  EXPECT_NE(sysctl_text.find("net.core.rmem_max = 4194304"), std::string::npos) << sysctl_text;
  // The units carry this install's paths.
  std::ifstream unit(units / "omni@.service");
  const std::string text((std::istreambuf_iterator<char>(unit)), {});
  EXPECT_NE(text.find("ExecStart=" + (d.path() / "prefix" / "bin").string() + "/omni-%i"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find((d.path() / "etc" / "omnirotor" / "omni.env").string()), std::string::npos);

  const RunResult again = install(d);
  ASSERT_EQ(again.exit_code.value_or(-1), 0) << again.output;
  EXPECT_NE(again.output.find(": 0 change(s)"), std::string::npos) << again.output;

  const fs::path env = d.path() / "etc" / "omnirotor" / "allocator.env";
  std::ofstream(env, std::ios::app) << "OMNI_LOG_LEVEL=debug\n";
  const RunResult edited = install(d);
  ASSERT_EQ(edited.exit_code.value_or(-1), 0) << edited.output;
  EXPECT_NE(edited.output.find("kept the local " + env.string()), std::string::npos)
      << edited.output;
  std::ifstream kept(env);
  const std::string kept_text((std::istreambuf_iterator<char>(kept)), {});
  EXPECT_NE(kept_text.find("OMNI_LOG_LEVEL=debug"), std::string::npos);
  EXPECT_TRUE(fs::exists(env.string() + ".dist"));
  EXPECT_NE(install(d).output.find(": 0 change(s)"), std::string::npos);
}

TEST(InstallCompanion, RefusesAnUnknownOption) {
  TempDir d;
  const RunResult r = install(d, {"--prefx", "/x"});
  EXPECT_EQ(r.exit_code.value_or(-1), 2) << r.output;
  EXPECT_NE(r.output.find("unknown option --prefx"), std::string::npos) << r.output;
}

// A vehicle that keeps the real-time pipeline on one CPU says so once, at install; the
// agent and everything else stay where the scheduler puts them.
TEST(InstallCompanion, PinsThePipelineWithDropInsAndRemovesThemOnNone) {
  TempDir d;
  // CPU 0 is online on any Linux machine; the installer refuses a CPU this machine lacks.
  const RunResult first = install(d, {"--pipeline-cpus", "0"});
  ASSERT_EQ(first.exit_code.value_or(-1), 0) << first.output;
  const fs::path units = d.path() / "etc" / "systemd" / "system";
  for (const char* svc : {"estimator", "controller", "allocator", "hal-px4", "hal-sim"}) {
    const fs::path dropin = units / (std::string("omni@") + svc + ".service.d") / "50-cpus.conf";
    ASSERT_TRUE(fs::exists(dropin)) << dropin;
    const Unit u = parse_unit(dropin);
    EXPECT_EQ(value(u, "Service", "CPUAffinity"), "0") << dropin;
    for (const auto& [key, v] : u.at("Service")) {
      EXPECT_TRUE(kKnownKeys.at("Service").contains(key)) << dropin << ": " << key;
    }
  }
  EXPECT_FALSE(fs::exists(units / "omni-xrce-agent.service.d"));
  EXPECT_NE(install(d, {"--pipeline-cpus", "0"}).output.find(": 0 change(s)"), std::string::npos);
  // Leaving the option out keeps what the vehicle chose.
  EXPECT_NE(install(d).output.find(": 0 change(s)"), std::string::npos);
  EXPECT_TRUE(fs::exists(units / "omni@estimator.service.d" / "50-cpus.conf"));

  const RunResult off = install(d, {"--pipeline-cpus", "none"});
  ASSERT_EQ(off.exit_code.value_or(-1), 0) << off.output;
  EXPECT_FALSE(fs::exists(units / "omni@estimator.service.d"));
  EXPECT_FALSE(fs::exists(units / "omni@hal-px4.service.d" / "50-cpus.conf"));
  EXPECT_TRUE(fs::exists(units / "omni@hal-px4.service.d" / "order.conf"));

  for (const char* bad : {"3-", "3-1", "1,,2"}) {
    const RunResult r = install(d, {"--pipeline-cpus", bad});
    EXPECT_EQ(r.exit_code.value_or(-1), 2) << bad << "\n" << r.output;
    EXPECT_NE(r.output.find("--pipeline-cpus: expected a CPU list"), std::string::npos) << r.output;
  }
  const RunResult absent = install(d, {"--pipeline-cpus", "0,1000"});
  EXPECT_EQ(absent.exit_code.value_or(-1), 2) << absent.output;
  EXPECT_NE(absent.output.find("--pipeline-cpus: CPU 1000 is not online here"), std::string::npos)
      << absent.output;
  EXPECT_FALSE(fs::exists(units / "omni@estimator.service.d"));
}

bool have_systemd_analyze() {
  return std::system("command -v systemd-analyze >/dev/null") == 0;
}

TEST(SystemdUnits, InstalledUnitsPassSystemdAnalyzeVerify) {
  if (!have_systemd_analyze()) GTEST_SKIP() << "systemd-analyze not installed; key checks only";
  TempDir d;
  ASSERT_EQ(install(d).exit_code.value_or(-1), 0);
  // verify insists that ExecStart's binary exists: the real services where
  // they are built, stand-ins for the PX4 HAL and the agent.
  const fs::path bin = d.path() / "prefix" / "bin";
  fs::create_directories(bin);
  const std::map<std::string, std::string> binaries{
      {"omni-estimator", OMNI_BIN_ESTIMATOR}, {"omni-controller", OMNI_BIN_CONTROLLER},
      {"omni-allocator", OMNI_BIN_ALLOCATOR}, {"omni-hal-sim", OMNI_BIN_HAL_SIM},
      {"omni-hal-px4", "/bin/true"},          {"MicroXRCEAgent", "/bin/true"}};
  for (const auto& [name, target] : binaries) fs::create_symlink(target, bin / name);
  const fs::path units = d.path() / "etc" / "systemd" / "system";
  std::vector<std::string> argv{"/usr/bin/env", "systemd-analyze", "verify", "--man=no"};
  for (const char* name : {"estimator", "controller", "allocator", "hal-sim", "hal-px4"}) {
    const fs::path instance = units / (std::string("omni@") + name + ".service");
    fs::copy_file(units / "omni@.service", instance);
    argv.push_back(instance.string());
  }
  argv.push_back((units / "omni.target").string());
  // The agent stays in /usr/local/bin whatever the prefix; point its copy at the stand-in.
  const fs::path agent = units / "omni-xrce-agent.service";
  std::string text;
  {
    std::ifstream in(agent);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string from = "/usr/local/bin/MicroXRCEAgent";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, from.size(), (bin / "MicroXRCEAgent").string());
  std::ofstream(agent) << text;
  argv.push_back(agent.string());
  const RunResult r = run(argv, 60s);
  EXPECT_EQ(r.exit_code.value_or(-1), 0) << r.output;
  EXPECT_EQ(r.output, "") << "systemd-analyze had remarks:\n" << r.output;
}

}  // namespace
}  // namespace omni::test
