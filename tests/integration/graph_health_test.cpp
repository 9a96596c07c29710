// The four services start as separate processes, find each other over DDS
// and report healthy; omnictl sees them, flags schema drift, and SIGTERM
// stops everything cleanly.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>

#include "graph_fixture.hpp"
#include "wait.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

class GraphHealth : public ::testing::TestWithParam<const char*> {};

TEST_P(GraphHealth, FourServicesReportHealthyWithinAFewSeconds) {
  Graph g;
  g.start_four(GetParam());
  const auto start = std::chrono::steady_clock::now();
  const RunResult r = g.omnictl({"status", "--expect", "4", "--timeout", "20"}, GetParam());
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 0) << r.output << g.logs();
  for (const char* name : {"estimator", "controller", "allocator", "hal-sim"}) {
    EXPECT_NE(r.output.find(name), std::string::npos) << name << " missing from\n" << r.output;
  }
  EXPECT_EQ(r.output.find("STALE"), std::string::npos) << r.output;
  EXPECT_LT(took, 10.0) << "omnictl took " << took << " s to see the graph";
}

INSTANTIATE_TEST_SUITE_P(Backends, GraphHealth, ::testing::Values("fastdds", "cyclonedds"),
                         [](const auto& info) { return std::string(info.param); });

TEST(GraphHealthMixed, ServicesOnBothBackendsSeeEachOther) {
  Graph g;
  g.start(kHalSim, "cyclonedds");
  g.start(kEstimator, "fastdds");
  g.start(kController, "cyclonedds");
  g.start(kAllocator, "fastdds");
  for (const char* tool_dds : {"fastdds", "cyclonedds"}) {
    const RunResult r = g.omnictl({"status", "--expect", "4", "--timeout", "20"}, tool_dds);
    ASSERT_TRUE(r.exit_code.has_value());
    EXPECT_EQ(*r.exit_code, 0) << "omnictl on " << tool_dds << "\n" << r.output << g.logs();
  }
}

TEST(GraphHealthSchema, AServiceBuiltFromOtherIdlIsFlagged) {
  Graph g;
  g.start_four("fastdds");
  Process& drift = g.start(kAllocatorDrift, "fastdds", {"--name", "allocator-drift"});
  const RunResult r = g.omnictl({"status", "--expect", "5", "--timeout", "20"});
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 3) << r.output << g.logs();
  EXPECT_NE(r.output.find("SCHEMA MISMATCH"), std::string::npos) << r.output;
  // Exactly the drifted row carries the mark.
  const auto row = r.output.find(std::to_string(drift.pid()));
  ASSERT_NE(row, std::string::npos) << r.output;
  const auto eol = r.output.find('\n', row);
  EXPECT_NE(r.output.substr(row, eol - row).find(" !"), std::string::npos) << r.output;
  int marked_rows = 0;
  for (std::size_t at = r.output.find(" ! "); at != std::string::npos;
       at = r.output.find(" ! ", at + 1)) {
    ++marked_rows;
  }
  EXPECT_EQ(marked_rows, 1) << r.output;
}

TEST(GraphHealthSchema, WithoutTheDriftedServiceTheGraphAgrees) {
  Graph g;
  g.start_four("fastdds");
  const RunResult r = g.omnictl({"status", "--expect", "4", "--timeout", "20"});
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("SCHEMA MISMATCH"), std::string::npos) << r.output;
}

TEST(GraphShutdown, SigtermStopsEveryServiceCleanlyAndLeavesNoProcess) {
  Graph g;
  g.start_four("fastdds");
  const RunResult r = g.omnictl({"status", "--expect", "4", "--timeout", "20"});
  ASSERT_EQ(r.exit_code.value_or(-1), 0) << r.output << g.logs();
  for (auto& p : g.processes()) p->signal(SIGTERM);
  for (auto& p : g.processes()) {
    const auto rc = p->wait(5s);
    ASSERT_TRUE(rc.has_value()) << "pid " << p->pid() << " ignored SIGTERM\n" << p->output();
    EXPECT_EQ(*rc, 0) << p->output();
    EXPECT_NE(p->output().find("stopped"), std::string::npos) << p->output();
    EXPECT_TRUE(p->group_gone()) << "pid " << p->pid() << " left processes behind";
  }
}

TEST(GraphShutdown, SigintStopsAServiceToo) {
  Graph g;
  Process& p = g.start(kController, "cyclonedds");
  // This line comes after the handlers are in place; a signal before them is the default's.
  ASSERT_TRUE(wait_until(
      [&] { return p.output().find(" on cyclonedds domain ") != std::string::npos; }, 30s))
      << p.output();
  p.signal(SIGINT);
  const auto rc = p.wait(10s);
  ASSERT_TRUE(rc.has_value()) << p.output();
  EXPECT_EQ(*rc, 0) << p.output();
}

}  // namespace
}  // namespace omni::test
