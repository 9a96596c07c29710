// Graph files: what a good file yields, and that a bad one names its field.
#include "omni/launch/graph_file.hpp"

#include <gtest/gtest.h>

#include <map>

namespace omni::launch {
namespace {

EnvLookup fake_env(std::map<std::string, std::string> vars) {
  return [vars](const std::string& name) -> std::optional<std::string> {
    const auto it = vars.find(name);
    if (it == vars.end()) return std::nullopt;
    return it->second;
  };
}

const char* kGood = R"(
graph: test
dds: cyclonedds
domain: 17
qos_profile: lockstep
log_level: debug
env: {SHARED: one}
defaults:
  restart: always
  backoff: {initial_s: 0.1, max_s: 2}
  health_timeout_s: 9
  cpus: 1
services:
  - name: estimator
    binary: omni-estimator
  - name: hal-sim
    binary: /opt/x/omni-hal-sim
    args: [--lockstep, "--seed=${SEED:-3}"]
    env: {EXTRA: "${HOME}/x"}
    after: [estimator]
    restart: never
    dds: fastdds
    stop_timeout_s: 1.5
    cpus: "0,2-3"
  - name: agent
    binary: MicroXRCEAgent
    health: false
    ready_after_s: 2
    max_restarts: 4
)";

TEST(GraphFile, AGoodFileGivesEveryFieldWithDefaultsApplied) {
  const GraphSpec g = parse_graph(kGood, "good.yaml", fake_env({{"HOME", "/home/u"}}));
  EXPECT_EQ(g.name, "test");
  EXPECT_EQ(g.dds, "cyclonedds");
  EXPECT_EQ(g.domain, 17);
  EXPECT_EQ(g.qos_profile, "lockstep");
  EXPECT_EQ(g.log_level, "debug");
  EXPECT_EQ(g.env.at("SHARED"), "one");
  ASSERT_EQ(g.services.size(), 3u);
  const ServiceSpec& est = g.services[0];
  EXPECT_EQ(est.restart, RestartPolicy::kAlways);  // from defaults
  EXPECT_DOUBLE_EQ(est.backoff.initial_s, 0.1);
  EXPECT_DOUBLE_EQ(est.backoff.max_s, 2.0);
  EXPECT_DOUBLE_EQ(est.health_timeout_s, 9.0);
  EXPECT_TRUE(est.health);
  EXPECT_EQ(est.cpus, std::vector<int>{1});  // from defaults
  const ServiceSpec& hal = g.services[1];
  EXPECT_EQ(hal.restart, RestartPolicy::kNever);  // its own wins
  EXPECT_EQ(hal.args, (std::vector<std::string>{"--lockstep", "--seed=3"}));
  EXPECT_EQ(hal.env.at("EXTRA"), "/home/u/x");
  EXPECT_EQ(hal.after, std::vector<std::string>{"estimator"});
  EXPECT_EQ(hal.dds, "fastdds");
  EXPECT_DOUBLE_EQ(hal.stop_timeout_s, 1.5);
  EXPECT_DOUBLE_EQ(hal.health_timeout_s, 9.0);
  EXPECT_EQ(hal.cpus, (std::vector<int>{0, 2, 3}));
  const ServiceSpec& agent = g.services[2];
  EXPECT_FALSE(agent.health);
  EXPECT_DOUBLE_EQ(agent.ready_after_s, 2.0);
  EXPECT_EQ(agent.max_restarts, 4);
}

// Each bad file must fail, and the message must name where.
struct BadCase {
  const char* yaml;
  const char* names;
};

class BadGraph : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadGraph, IsRefusedNamingTheField) {
  try {
    parse_graph(GetParam().yaml, "bad.yaml", fake_env({}));
    FAIL() << "accepted:\n" << GetParam().yaml;
  } catch (const GraphFileError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("bad.yaml: ", 0), 0u) << what;
    EXPECT_NE(what.find(GetParam().names), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadGraph,
    ::testing::Values(
        BadCase{"graph: g\nservices: [{name: a, binary: b, restart: sometimes}]\n",
                "services[0].restart: expected one of always, never, on-failure, got 'sometimes'"},
        BadCase{"services: [{name: a, binary: b}]\n", "graph: missing"},
        BadCase{"graph: g\n", "services: missing"},
        BadCase{"graph: g\nservices: []\n", "services: expected a non-empty list"},
        BadCase{"graph: g\nservices: [{name: a}]\n", "services[0].binary: missing"},
        BadCase{"graph: g\nservices: [{name: a, binary: b}, {name: a, binary: c}]\n",
                "services[1].name: 'a' appears twice"},
        BadCase{"graph: g\nservices: [{name: Bad Name, binary: b}]\n", "services[0].name"},
        BadCase{"graph: g\nservices: [{name: a, binary: b, after: [z]}]\n",
                "services[0].after[0]: no service named 'z'"},
        BadCase{"graph: g\nservices: [{name: a, binary: b, after: [c]}, "
                "{name: c, binary: b, after: [a]}]\n",
                "dependency cycle among a, c"},
        BadCase{"graph: g\ndomain: 500\nservices: [{name: a, binary: b}]\n",
                "domain: must be in [0, 232], got 500"},
        BadCase{"graph: g\ndds: zeromq\nservices: [{name: a, binary: b}]\n", "dds: expected"},
        BadCase{"graph: g\nservices: [{name: a, binary: b, health_timeout_s: soon}]\n",
                "services[0].health_timeout_s: expected a number, got soon"},
        BadCase{"graph: g\nservices: [{name: a, binary: b, health_timeout_s: \"5\"}]\n",
                "services[0].health_timeout_s: expected a number, got the string \"5\""},
        BadCase{"graph: g\nservices: [{name: a, binary: b, health: 'false'}]\n",
                "services[0].health: expected true or false, got the string \"false\""},
        BadCase{"graph: g\ndomain: '7'\nservices: [{name: a, binary: b}]\n",
                "domain: expected an integer, got the string \"7\""},
        BadCase{"graph: g\nservices: [{name: a, binary: b, args: --x}]\n",
                "services[0].args: expected a list"},
        BadCase{"graph: g\nservices: [{name: a, binary: b, restrat: always}]\n",
                "services[0].restrat: unknown field"},
        BadCase{"graph: g\ndefaults: {backoff: {initial_s: 3, max_s: 1}}\n"
                "services: [{name: a, binary: b}]\n",
                "defaults.backoff.max_s: must not be below initial_s (3)"},
        BadCase{"graph: g\ndefaults: {backoff: {initial_s: 0.2, max_s: 5}}\n"
                "services: [{name: a, binary: b, backoff: {initial_s: 8}}]\n",
                "services[0].backoff.initial_s: must not be above max_s (5, which this mapping "
                "does not set)"},
        BadCase{"graph: g\nservices: [{name: a, binary: b, args: [\"${NOPE}\"]}]\n",
                "services[0].args[0]: variable NOPE is not set"},
        BadCase{"graph: g\nservices: [{name: a, binary: b, env: {1X: y}}]\n",
                "services[0].env.1X: not a valid environment variable name"},
        BadCase{"graph: g\nservices: [{name: a, binary: b, cpus: 3-1}]\n",
                "services[0].cpus: range '3-1' runs backwards"},
        BadCase{"graph: g\ndefaults: {cpus: all}\nservices: [{name: a, binary: b}]\n",
                "defaults.cpus: expected a CPU list like 1, 0,2 or 2-3, got 'all'"},
        BadCase{"graph: g\ndomain: 0\ndomain: 7\nservices: [{name: a, binary: b}]\n",
                "domain: duplicate field"},
        BadCase{"graph: g\nservices: [{name: a, binary: b, binary: c}]\n",
                "services[0].binary: duplicate field"},
        BadCase{"graph: g\nservices: [{name: a, binary: b, env: {X: 1, X: 2}}]\n",
                "services[0].env.X: duplicate variable"},
        BadCase{"graph: [unclosed\n", "not valid YAML"}));

TEST(GraphFile, AMissingFileIsNamed) {
  EXPECT_THROW(
      {
        try {
          load_graph_file("/nonexistent/graph.yaml");
        } catch (const GraphFileError& e) {
          EXPECT_NE(std::string(e.what()).find("/nonexistent/graph.yaml"), std::string::npos);
          throw;
        }
      },
      GraphFileError);
}

TEST(ExpandVariables, SetUnsetDefaultAndEscape) {
  const auto env = fake_env({{"A", "1"}, {"EMPTY", ""}});
  EXPECT_EQ(expand_variables("x${A}y", "f", env), "x1y");
  EXPECT_EQ(expand_variables("${B:-two}", "f", env), "two");
  EXPECT_EQ(expand_variables("${EMPTY:-d}", "f", env), "d");  // as the shell's :-
  EXPECT_EQ(expand_variables("${EMPTY}", "f", env), "");
  EXPECT_EQ(expand_variables("$$A $5", "f", env), "$A $5");
  EXPECT_THROW(expand_variables("${A", "f", env), GraphFileError);
  EXPECT_THROW(expand_variables("${1A}", "f", env), GraphFileError);
}

// The shipped graph files parse, and say what their users rely on.
TEST(ShippedGraphs, SimStartsThePipelineBeforeTheHal) {
  const GraphSpec g =
      load_graph_file(std::string(OMNI_SOURCE_DIR) + "/deploy/graphs/sim.yaml", fake_env({}));
  ASSERT_EQ(g.services.size(), 4u);
  const auto& hal = g.services.back();
  EXPECT_EQ(hal.name, "hal-sim");
  EXPECT_EQ(hal.binary, "omni-hal-sim");
  EXPECT_EQ(hal.after, (std::vector<std::string>{"estimator", "controller", "allocator"}));
  for (const auto& s : g.services) EXPECT_EQ(s.restart, RestartPolicy::kOnFailure) << s.name;
}

TEST(ShippedGraphs, CompanionRunsTheAgentAndThePx4Hal) {
  const GraphSpec g =
      load_graph_file(std::string(OMNI_SOURCE_DIR) + "/deploy/graphs/companion.yaml", fake_env({}));
  ASSERT_EQ(g.services.size(), 5u);
  EXPECT_EQ(g.services[0].name, "xrce-agent");
  EXPECT_FALSE(g.services[0].health);
  EXPECT_EQ(g.services[0].args[2], "/dev/ttyAMA0");
  EXPECT_EQ(g.services.back().binary, "omni-hal-px4");
  for (const auto& s : g.services) EXPECT_EQ(s.restart, RestartPolicy::kAlways) << s.name;
}

}  // namespace
}  // namespace omni::launch
