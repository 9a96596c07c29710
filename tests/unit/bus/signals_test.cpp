#include "omni/bus/signals.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>

#include "omni/bus/executor.hpp"

namespace omni::bus {
namespace {

// Its own process (gtest_discover_tests runs each test alone), so the
// process-wide shutdown flag does not leak into other tests.
TEST(Signals, SigtermStopsASpinningExecutor) {
  install_shutdown_handlers();
  Executor ex;
  ex.add_timer(std::chrono::milliseconds(5), [] { std::raise(SIGTERM); });
  const auto start = std::chrono::steady_clock::now();
  ex.spin();
  EXPECT_TRUE(shutdown_requested());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

}  // namespace
}  // namespace omni::bus
