// CPU lists in the syntax of taskset -c and systemd's CPUAffinity=, and the launcher's check
// that a graph pins its services only where the launcher itself may run.
#include "omni/launch/cpu_list.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

namespace omni::launch {
namespace {

TEST(CpuList, ParsesSinglesRangesAndRepeatsIntoOneAscendingList) {
  EXPECT_EQ(parse_cpu_list("1"), std::vector<int>{1});
  EXPECT_EQ(parse_cpu_list("3,0"), (std::vector<int>{0, 3}));
  EXPECT_EQ(parse_cpu_list("2-4,3,7"), (std::vector<int>{2, 3, 4, 7}));
  EXPECT_EQ(format_cpu_list({0, 2, 3, 4, 7}), "0,2-4,7");
  EXPECT_EQ(format_cpu_list(parse_cpu_list("5,1-2")), "1-2,5");
}

TEST(CpuList, RefusesWhatIsNotACpuList) {
  for (const char* bad : {"", "x", "1,", ",1", "-1", "1-", "1--2", "1.5", " 1", "4-2", "99999"}) {
    EXPECT_THROW(parse_cpu_list(bad), std::invalid_argument) << "'" << bad << "'";
  }
}

TEST(CpuList, ThisProcessMayRunSomewhere) {
  const auto cpus = allowed_cpus();
  ASSERT_FALSE(cpus.empty());
  EXPECT_TRUE(std::is_sorted(cpus.begin(), cpus.end()));
}

TEST(CpuList, AServicePinnedOutsideTheLaunchersCpusIsNamed) {
  GraphSpec g;
  g.services.resize(2);
  g.services[0].name = "estimator";
  g.services[1].name = "allocator";
  g.services[0].cpus = {1};
  EXPECT_NO_THROW(check_cpus(g, {0, 1}));
  g.services[1].cpus = {1, 5};
  try {
    check_cpus(g, {0, 1});
    FAIL() << "accepted CPU 5 of 0-1";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "allocator: cpus 1,5: CPU 5 is not one this launcher may use (0-1)");
  }
}

}  // namespace
}  // namespace omni::launch
