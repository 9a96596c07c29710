#include "omni/ctl/graph_status.hpp"

#include <gtest/gtest.h>

namespace omni::ctl {
namespace {

using namespace std::chrono_literals;

msg::Health health(const char* name, int pid, std::uint8_t state, const char* hash) {
  msg::Health h;
  h.service.assign(name);
  h.pid = pid;
  h.state = state;
  h.schema_hash.assign(hash);
  return h;
}

TEST(GraphStatus, CountsFreshOkAndNotImplementedServicesAsHealthy) {
  GraphStatus g("aaaa");
  const SteadyTime t0{};
  g.on_health(health("estimator", 1, msg::SERVICE_OK, "aaaa"), t0);
  g.on_health(health("controller", 2, msg::SERVICE_NOT_IMPLEMENTED, "aaaa"), t0);
  g.on_health(health("allocator", 3, msg::SERVICE_DEGRADED, "aaaa"), t0);
  g.on_health(health("hal-sim", 4, msg::SERVICE_ERROR, "aaaa"), t0);
  EXPECT_EQ(g.healthy_count(t0 + 1s), 2);
  EXPECT_FALSE(g.schema_mismatch(t0 + 1s));
}

TEST(GraphStatus, AServiceNotHeardForThreeSecondsIsStaleThenForgotten) {
  GraphStatus g("aaaa");
  const SteadyTime t0{};
  g.on_health(health("estimator", 1, msg::SERVICE_OK, "aaaa"), t0);
  EXPECT_EQ(g.healthy_count(t0 + 2900ms), 1);
  const auto rows = g.rows(t0 + 3100ms);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_FALSE(rows[0].fresh);
  EXPECT_FALSE(rows[0].healthy);
  EXPECT_TRUE(g.rows(t0 + 31s).empty());
}

TEST(GraphStatus, AStoppingServiceIsNotHealthy) {
  GraphStatus g("aaaa");
  g.on_health(health("estimator", 1, msg::SERVICE_STOPPING, "aaaa"), SteadyTime{});
  EXPECT_EQ(g.healthy_count(SteadyTime{}), 0);
}

TEST(GraphStatus, FlagsAHashOtherThanItsOwnAndOnlyThatRow) {
  GraphStatus g("aaaa");
  const SteadyTime t0{};
  g.on_health(health("estimator", 1, msg::SERVICE_OK, "aaaa"), t0);
  g.on_health(health("allocator", 2, msg::SERVICE_OK, "bbbb"), t0);
  EXPECT_TRUE(g.schema_mismatch(t0));
  for (const auto& r : g.rows(t0)) EXPECT_EQ(r.schema_mismatch, r.service == "allocator");
  const std::string table = format_table(g.rows(t0), "aaaa");
  EXPECT_NE(table.find("SCHEMA MISMATCH"), std::string::npos) << table;
}

TEST(GraphStatus, AStaleDriftedServiceNoLongerBlocks) {
  GraphStatus g("aaaa");
  const SteadyTime t0{};
  g.on_health(health("allocator", 2, msg::SERVICE_OK, "bbbb"), t0);
  g.on_health(health("estimator", 1, msg::SERVICE_OK, "aaaa"), t0 + 10s);
  EXPECT_FALSE(g.schema_mismatch(t0 + 10s));
}

TEST(GraphStatus, TwoInstancesOfOneServiceAreTwoRows) {
  GraphStatus g("aaaa");
  g.on_health(health("hal-sim", 10, msg::SERVICE_OK, "aaaa"), SteadyTime{});
  g.on_health(health("hal-sim", 11, msg::SERVICE_OK, "aaaa"), SteadyTime{});
  EXPECT_EQ(g.rows(SteadyTime{}).size(), 2u);
}

}  // namespace
}  // namespace omni::ctl
