// How long a parent waits for omni-launch to stop a graph before killing it: long enough for
// every service's own stop timeout in turn, or one that ignores SIGTERM outlives the launcher.
#include "omni/launch/stop_budget.hpp"

#include <gtest/gtest.h>

namespace omni::launch {
namespace {

GraphSpec graph_with_stop_timeouts(std::initializer_list<double> timeouts_s) {
  GraphSpec g;
  for (double t : timeouts_s) {
    ServiceSpec s;
    s.name = "s" + std::to_string(g.services.size());
    s.stop_timeout_s = t;
    g.services.push_back(s);
  }
  return g;
}

TEST(StopBudget, CoversEveryServicesStopTimeoutInTurn) {
  using std::chrono::seconds;
  // Two services of 20 s: the 30 s a parent used to wait killed the launcher before it had
  // killed the second.
  const auto two = stop_budget(graph_with_stop_timeouts({20.0, 20.0}));
  EXPECT_GE(two, seconds(40));
  EXPECT_LE(two, seconds(60));
  const auto sim = stop_budget(graph_with_stop_timeouts({5.0, 5.0, 5.0, 5.0}));
  EXPECT_GE(sim, seconds(20));
  EXPECT_LT(sim, two);
  EXPECT_GT(stop_budget(GraphSpec{}), seconds(0)) << "the launcher's own exit";
}

}  // namespace
}  // namespace omni::launch
