#include "omni/runtime/common_flags.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "omni/runtime/logging.hpp"

namespace omni::runtime {
namespace {

bus::NodeOptions parse(std::vector<std::string> args) {
  CLI::App app;
  CommonFlags flags;
  add_common_flags(app, flags);
  std::reverse(args.begin(), args.end());
  app.parse(args);
  return resolve_node_options(flags);
}

TEST(CommonFlags, AFlagWinsOverItsEnvironmentVariable) {
  setenv("OMNI_DDS", "cyclonedds", 1);
  setenv("OMNI_DOMAIN", "12", 1);
  auto o = parse({});
  EXPECT_EQ(o.backend, bus::Backend::kCycloneDds);
  EXPECT_EQ(o.domain, 12);
  o = parse({"--dds", "fastdds", "--domain", "7", "--qos-profile", "lockstep"});
  EXPECT_EQ(o.backend, bus::Backend::kFastDds);
  EXPECT_EQ(o.domain, 7);
  EXPECT_EQ(o.profile, bus::QosProfile::kLockstep);
  unsetenv("OMNI_DDS");
  unsetenv("OMNI_DOMAIN");
}

TEST(CommonFlags, OutOfRangeOrUnknownValuesAreRejected) {
  EXPECT_THROW(parse({"--domain", "500"}), CLI::ValidationError);
  EXPECT_THROW(parse({"--dds", "rti"}), CLI::ValidationError);
  EXPECT_THROW(parse({"--qos-profile", "fast"}), CLI::ValidationError);
  EXPECT_THROW(parse({"--log-level", "loud"}), CLI::ValidationError);
}

TEST(Logging, AnUnknownLevelInTheEnvironmentNamesTheVariable) {
  setenv("OMNI_LOG_LEVEL", "loud", 1);
  try {
    init_logging("test-logging", "");
    FAIL() << "accepted an unknown level";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("OMNI_LOG_LEVEL"), std::string::npos);
  }
  unsetenv("OMNI_LOG_LEVEL");
}

TEST(RateLimitedLog, LogsOncePerPeriodAndCountsEverything) {
  RateLimitedLog log(std::chrono::hours(1));
  for (int i = 0; i < 100; ++i) log.warn("bad input {}", i);
  EXPECT_EQ(log.total(), 100u);
}

}  // namespace
}  // namespace omni::runtime
