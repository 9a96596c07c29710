#include "omni/launch/start_order.hpp"

#include <gtest/gtest.h>

#include "omni/launch/graph_file.hpp"

namespace omni::launch {
namespace {

GraphSpec graph(std::vector<std::pair<std::string, std::vector<std::string>>> services) {
  GraphSpec g;
  for (auto& [name, after] : services) {
    ServiceSpec s;
    s.name = name;
    s.binary = "x";
    s.after = after;
    g.services.push_back(s);
  }
  return g;
}

std::vector<std::string> names(const GraphSpec& g) {
  std::vector<std::string> out;
  for (auto i : start_order(g)) out.push_back(g.services[i].name);
  return out;
}

TEST(StartOrder, IndependentServicesKeepFileOrder) {
  EXPECT_EQ(names(graph({{"c", {}}, {"a", {}}, {"b", {}}})),
            (std::vector<std::string>{"c", "a", "b"}));
}

TEST(StartOrder, EveryServiceComesAfterWhatItNames) {
  // hal first in the file, but it waits for the other three.
  EXPECT_EQ(names(graph(
                {{"hal", {"est", "ctl", "alloc"}}, {"ctl", {"est"}}, {"alloc", {}}, {"est", {}}})),
            (std::vector<std::string>{"alloc", "est", "ctl", "hal"}));
}

TEST(StartOrder, ACycleIsRefusedNamingItsMembers) {
  try {
    start_order(graph({{"ok", {}}, {"a", {"b"}}, {"b", {"a"}}}));
    FAIL();
  } catch (const GraphFileError& e) {
    EXPECT_NE(std::string(e.what()).find("a, b"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("ok"), std::string::npos) << e.what();
  }
}

TEST(StartOrder, ASelfDependencyIsACycle) {
  EXPECT_THROW(start_order(graph({{"a", {"a"}}})), GraphFileError);
}

}  // namespace
}  // namespace omni::launch
