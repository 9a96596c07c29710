#include "omni/bus/options.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace omni::bus {
namespace {

class OptionsFromEnv : public ::testing::Test {
 protected:
  void TearDown() override {
    unsetenv("OMNI_DDS");
    unsetenv("OMNI_DOMAIN");
    unsetenv("OMNI_QOS_PROFILE");
  }
};

TEST_F(OptionsFromEnv, DefaultsToFastDdsOnDomainZeroInRealtime) {
  const NodeOptions o = options_from_env();
  EXPECT_EQ(o.backend, Backend::kFastDds);
  EXPECT_EQ(o.domain, 0);
  EXPECT_EQ(o.profile, QosProfile::kRealtime);
}

TEST_F(OptionsFromEnv, ReadsEachVariable) {
  setenv("OMNI_DDS", "cyclonedds", 1);
  setenv("OMNI_DOMAIN", "42", 1);
  setenv("OMNI_QOS_PROFILE", "lockstep", 1);
  const NodeOptions o = options_from_env();
  EXPECT_EQ(o.backend, Backend::kCycloneDds);
  EXPECT_EQ(o.domain, 42);
  EXPECT_EQ(o.profile, QosProfile::kLockstep);
}

TEST_F(OptionsFromEnv, ABadValueNamesTheVariable) {
  setenv("OMNI_DDS", "opendds", 1);
  try {
    options_from_env();
    FAIL() << "accepted an unknown backend";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("OMNI_DDS"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("opendds"), std::string::npos);
  }
  unsetenv("OMNI_DDS");
  for (const char* bad : {"-1", "233", "7x", "", " 3"}) {
    setenv("OMNI_DOMAIN", bad, 1);
    if (*bad == '\0') {
      EXPECT_NO_THROW(options_from_env());  // empty means unset
      continue;
    }
    EXPECT_THROW(options_from_env(), std::invalid_argument) << "OMNI_DOMAIN=" << bad;
  }
  unsetenv("OMNI_DOMAIN");
  setenv("OMNI_QOS_PROFILE", "fast", 1);
  EXPECT_THROW(options_from_env(), std::invalid_argument);
}

}  // namespace
}  // namespace omni::bus
