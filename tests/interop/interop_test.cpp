// Every type of the contract crosses between the backends in both directions
// with every field intact: the generated converters and the two generators'
// wire layouts agree (DESIGN.md §4).
#include <gtest/gtest.h>

#include <optional>

#include "domain_lease.hpp"
#include "omni/bus/node.hpp"
#include "omni/msg/test_pattern.hpp"
#include "omni/msg/type_support.hpp"
#include "wait.hpp"

namespace omni::bus {
namespace {

using namespace std::chrono_literals;

template <class T>
class Interop : public ::testing::Test {};

using AllTypes = ::testing::Types<OMNI_MSG_ALL_TYPES>;
TYPED_TEST_SUITE(Interop, AllTypes);

template <class T>
void cross(Backend from, Backend to, std::uint32_t seed) {
  NodeOptions o;
  o.domain = test::test_domain();
  o.profile = QosProfile::kLockstep;
  o.backend = from;
  Node writer_node(std::string("w-") + std::string(to_string(from)), o);
  o.backend = to;
  Node reader_node(std::string("r-") + std::string(to_string(to)), o);
  std::string name = std::string("interop_") + T::kTypeName + "_" + std::to_string(seed);
  for (char& c : name) {
    if (c == ':') c = '_';  // DDS topic names take no ':'
  }
  const Topic<T> topic{name.c_str(), qos::kLockstepStream, qos::kLockstepStream};
  auto pub = writer_node.publish(topic);
  std::optional<T> got;
  auto sub = reader_node.subscribe(topic, [&](const T& m) { got = m; });
  ASSERT_TRUE(
      test::spin_until([&] { return pub.matched() == 1 && sub.matched() == 1; }, 15s, reader_node))
      << T::kTypeName << " did not match from " << to_string(from) << " to " << to_string(to);
  T sent{};
  msg::test::fill_pattern(sent, seed);
  ASSERT_FALSE(sent == T{}) << "the pattern must not be the default value";
  ASSERT_TRUE(pub.write(sent));
  ASSERT_TRUE(test::spin_until([&] { return got.has_value(); }, 10s, reader_node))
      << T::kTypeName << " did not arrive from " << to_string(from) << " to " << to_string(to);
  EXPECT_TRUE(*got == sent) << T::kTypeName << " changed between " << to_string(from) << " and "
                            << to_string(to);
}

TYPED_TEST(Interop, FastDdsWriterToCycloneReader) {
  cross<TypeParam>(Backend::kFastDds, Backend::kCycloneDds, 1);
}

TYPED_TEST(Interop, CycloneWriterToFastDdsReader) {
  cross<TypeParam>(Backend::kCycloneDds, Backend::kFastDds, 2);
}

}  // namespace
}  // namespace omni::bus
