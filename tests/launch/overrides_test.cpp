#include "omni/launch/overrides.hpp"

#include <gtest/gtest.h>

#include <map>

namespace omni::launch {
namespace {

EnvLookup env_of(std::map<std::string, std::string> vars) {
  return [vars](const std::string& n) -> std::optional<std::string> {
    const auto it = vars.find(n);
    if (it == vars.end()) return std::nullopt;
    return it->second;
  };
}

GraphSpec mixed() {
  return parse_graph(
      "graph: g\ndomain: 3\nservices:\n"
      "  - {name: a, binary: x, dds: cyclonedds}\n"
      "  - {name: b, binary: y, args: [--one]}\n",
      "g.yaml", env_of({}));
}

TEST(Overrides, FlagsBeatTheEnvironmentWhichBeatsTheFile) {
  GraphSpec g = mixed();
  apply_overrides(g, {}, env_of({}));
  EXPECT_EQ(g.domain, 3);
  EXPECT_EQ(g.dds, "fastdds");
  EXPECT_EQ(g.services[0].dds, "cyclonedds");  // the env does not flatten a mixed graph

  g = mixed();
  apply_overrides(g, {}, env_of({{"OMNI_DOMAIN", "44"}, {"OMNI_QOS_PROFILE", "lockstep"}}));
  EXPECT_EQ(g.domain, 44);
  EXPECT_EQ(g.qos_profile, "lockstep");

  g = mixed();
  Overrides o;
  o.domain = 7;
  o.dds = "cyclonedds";
  apply_overrides(g, o, env_of({{"OMNI_DOMAIN", "44"}, {"OMNI_DDS", "fastdds"}}));
  EXPECT_EQ(g.domain, 7);
  EXPECT_EQ(g.dds, "cyclonedds");
  EXPECT_EQ(g.services[0].dds, "");  // --dds means every process
}

TEST(Overrides, ExtraArgsGoToTheirService) {
  GraphSpec g = mixed();
  Overrides o;
  o.extra_args = {"b=--lockstep", "b=--seed=4"};
  apply_overrides(g, o, env_of({}));
  EXPECT_EQ(g.services[1].args, (std::vector<std::string>{"--one", "--lockstep", "--seed=4"}));
  EXPECT_TRUE(g.services[0].args.empty());
}

TEST(Overrides, CpusPinEveryServiceReplacingTheirOwn) {
  GraphSpec g = parse_graph(
      "graph: g\nservices:\n  - {name: a, binary: x, cpus: 0}\n  - {name: b, binary: y}\n",
      "g.yaml", env_of({}));
  Overrides o;
  o.cpus = "1,3";
  apply_overrides(g, o, env_of({}));
  EXPECT_EQ(g.services[0].cpus, (std::vector<int>{1, 3}));
  EXPECT_EQ(g.services[1].cpus, (std::vector<int>{1, 3}));
}

TEST(Overrides, BadValuesNameTheFlagOrVariable) {
  auto message = [](Overrides o, std::map<std::string, std::string> env) {
    GraphSpec g = mixed();
    try {
      apply_overrides(g, o, env_of(env));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  Overrides unknown;
  unknown.extra_args = {"zz=--x"};
  EXPECT_NE(message(unknown, {}).find("--arg: no service named 'zz'"), std::string::npos);
  Overrides malformed;
  malformed.extra_args = {"--x"};
  EXPECT_NE(message(malformed, {}).find("--arg: expected SERVICE=ARG"), std::string::npos);
  EXPECT_NE(message({}, {{"OMNI_DOMAIN", "4x"}}).find("OMNI_DOMAIN"), std::string::npos);
  EXPECT_NE(message({}, {{"OMNI_DOMAIN", "999"}}).find("OMNI_DOMAIN"), std::string::npos);
  EXPECT_NE(message({}, {{"OMNI_DDS", "zmq"}}).find("OMNI_DDS"), std::string::npos);
  Overrides cpus;
  cpus.cpus = "1-";
  EXPECT_NE(message(cpus, {}).find("--cpus: expected a CPU list"), std::string::npos);
}

}  // namespace
}  // namespace omni::launch
