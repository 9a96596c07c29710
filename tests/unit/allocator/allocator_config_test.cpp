#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "omni/allocator/allocator_config.hpp"

namespace omni::allocator {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_allocator_config(text, "test.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(AllocatorConfig, ReadsBothKeys) {
  const PipelineOptions o =
      parse_allocator_config("allocator: constrained\nblend_window_s: 0.1\n", "t");
  EXPECT_EQ(o.allocator, "constrained");
  EXPECT_DOUBLE_EQ(o.blend_window_s, 0.1);
  const PipelineOptions d = parse_allocator_config("{}", "t");
  EXPECT_EQ(d.allocator, "pseudo_inverse");
  EXPECT_DOUBLE_EQ(d.blend_window_s, 0.05);
}

// An empty file (or one of comments only) is more often a truncated or wrong one than a wish for
// the defaults, which `{}` says.
TEST(AllocatorConfig, AnEmptyFileIsRefused) {
  EXPECT_NE(error_of("").find("is empty"), std::string::npos) << error_of("");
  EXPECT_NE(error_of("# allocator: constrained\n").find("write {}"), std::string::npos);
}

TEST(AllocatorConfig, ErrorsNameTheField) {
  EXPECT_NE(error_of("allocator: magic\n").find("allocator: unknown allocator 'magic'"),
            std::string::npos);
  EXPECT_NE(error_of("blend_window_s: 3\n").find("blend_window_s"), std::string::npos);
  EXPECT_NE(error_of("blend_window_s: soon\n").find("blend_window_s"), std::string::npos);
  // YAML says a quoted number is text.
  EXPECT_NE(error_of("blend_window_s: \"0.1\"\n").find("blend_window_s: expected a number"),
            std::string::npos);
  EXPECT_NE(error_of("alocator: constrained\n").find("alocator: unknown key"), std::string::npos);
  EXPECT_NE(error_of("allocator: constrained\nallocator: conventional\n")
                .find("allocator: duplicate key"),
            std::string::npos);
}

TEST(AllocatorConfig, TheShippedFileLoads) {
  const PipelineOptions o =
      load_allocator_config(std::string(OMNI_SOURCE_DIR) + "/deploy/allocator.yaml");
  EXPECT_EQ(o.allocator, "pseudo_inverse");
}

}  // namespace
}  // namespace omni::allocator
