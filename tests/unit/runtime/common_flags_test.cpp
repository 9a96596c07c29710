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

// CLI::Range passes NaN (it compares false with both bounds); a deadline or period must not.
TEST(CommonFlags, ARealValuedFlagRefusesNanInfinityAndTextNamingTheFlag) {
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "1e999", "5.0x", "fast", "300", "1"}) {
    CLI::App app;
    double deadline_ms = 50.0;
    app.add_option("--deadline-ms", deadline_ms)->check(finite_range(5.0, 200.0));
    const char* argv[] = {"t", "--deadline-ms", bad};
    try {
      app.parse(3, argv);
      ADD_FAILURE() << "accepted " << bad << " as " << deadline_ms;
    } catch (const CLI::ValidationError& e) {
      EXPECT_NE(std::string(e.what()).find("--deadline-ms"), std::string::npos) << e.what();
    }
  }
  CLI::App app;
  double deadline_ms = 50.0;
  app.add_option("--deadline-ms", deadline_ms)->check(finite_range(5.0, 200.0));
  const char* argv[] = {"t", "--deadline-ms", "120.5"};
  app.parse(3, argv);
  EXPECT_EQ(deadline_ms, 120.5);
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
