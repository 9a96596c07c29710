// What omni-launch tells each service through its environment.
#include "omni/launch/service_environment.hpp"

#include <gtest/gtest.h>

namespace omni::launch {
namespace {

TEST(ServiceEnvironment, CarriesTheGraphsSettingsTheRestartCountAndTheStopTimeout) {
  GraphSpec g;
  g.dds = "fastdds";
  g.domain = 42;
  g.qos_profile = "lockstep";
  g.env["SHARED"] = "graph";
  ServiceSpec s;
  s.name = "hal-sim";
  s.dds = "cyclonedds";
  s.env["SHARED"] = "service";
  s.stop_timeout_s = 7.5;
  const auto env = service_environment(g, s, 2);
  EXPECT_EQ(env.at("OMNI_DDS"), "cyclonedds");
  EXPECT_EQ(env.at("OMNI_DOMAIN"), "42");
  EXPECT_EQ(env.at("OMNI_QOS_PROFILE"), "lockstep");
  EXPECT_EQ(env.at("OMNI_RESTART_COUNT"), "2");
  EXPECT_EQ(env.at("SHARED"), "service");
  // The service ends a hung stop itself within four fifths of this (runtime::stop_budget_from_env).
  EXPECT_EQ(env.at("OMNI_STOP_TIMEOUT_S"), "7.5");
  EXPECT_EQ(env.count("OMNI_LOG_LEVEL"), 0u);
}

}  // namespace
}  // namespace omni::launch
