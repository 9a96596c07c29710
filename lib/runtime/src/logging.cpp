#include "omni/runtime/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace omni::runtime {

void init_logging(std::string_view service, std::string_view level_flag) {
  std::string level(level_flag);
  if (level.empty()) {
    const char* env = std::getenv("OMNI_LOG_LEVEL");
    level = env != nullptr ? env : "info";
  }
  const auto parsed = spdlog::level::from_str(level);
  // from_str maps anything unknown to off; only "off" itself may mean off.
  if (parsed == spdlog::level::off && level != "off") {
    throw std::invalid_argument("OMNI_LOG_LEVEL: unknown level '" + level + "'");
  }
  auto logger = spdlog::stderr_color_mt(std::string(service));
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e [%n] [%^%l%$] %v");
  logger->set_level(parsed);
  spdlog::set_default_logger(logger);
}

}  // namespace omni::runtime
