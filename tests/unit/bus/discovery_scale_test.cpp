// The host-only profiles must still discover many participants (DESIGN.md §4:
// without multicast each vendor caps the peers it probes).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "domain_lease.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "wait.hpp"

namespace omni::bus {
namespace {

using namespace std::chrono_literals;

class DiscoveryScale : public ::testing::TestWithParam<Backend> {};

TEST_P(DiscoveryScale, TwentyParticipantsAllMatchEachOther) {
  constexpr int kCount = 20;
  NodeOptions o;
  o.backend = GetParam();
  o.domain = test::test_domain();
  std::vector<std::unique_ptr<Node>> nodes;
  std::vector<Publisher<msg::Health>> pubs;
  std::vector<Subscription> subs;
  for (int i = 0; i < kCount; ++i) {
    nodes.push_back(std::make_unique<Node>("p" + std::to_string(i), o));
    pubs.push_back(nodes.back()->publish(topics::health));
    subs.push_back(nodes.back()->subscribe(topics::health, [](const msg::Health&) {}));
  }
  const bool all = test::wait_until(
      [&] {
        for (int i = 0; i < kCount; ++i) {
          if (subs[static_cast<std::size_t>(i)].matched() != kCount) return false;
          if (pubs[static_cast<std::size_t>(i)].matched() != kCount) return false;
        }
        return true;
      },
      30s);
  std::string counts;
  for (auto& s : subs) counts += std::to_string(s.matched()) + " ";
  EXPECT_TRUE(all) << "matched writers per participant: " << counts;
}

TEST(DiscoveryScaleMixed, FastDdsAndCycloneParticipantsShareOneHostDomain) {
  std::vector<std::unique_ptr<Node>> nodes;
  std::vector<Subscription> subs;
  std::vector<Publisher<msg::Health>> pubs;
  for (int i = 0; i < 10; ++i) {
    NodeOptions o;
    o.backend = i % 2 ? Backend::kCycloneDds : Backend::kFastDds;
    o.domain = test::test_domain();
    nodes.push_back(std::make_unique<Node>("m" + std::to_string(i), o));
    pubs.push_back(nodes.back()->publish(topics::health));
    subs.push_back(nodes.back()->subscribe(topics::health, [](const msg::Health&) {}));
  }
  const bool all = test::wait_until(
      [&] {
        for (auto& s : subs) {
          if (s.matched() != 10) return false;
        }
        return true;
      },
      30s);
  std::string counts;
  for (auto& s : subs) counts += std::to_string(s.matched()) + " ";
  EXPECT_TRUE(all) << "matched writers per participant: " << counts;
}

INSTANTIATE_TEST_SUITE_P(Backends, DiscoveryScale,
                         ::testing::Values(Backend::kFastDds, Backend::kCycloneDds),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace omni::bus
