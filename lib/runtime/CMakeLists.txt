# What every omnirotor process shares: common flags, logging, health.
add_library(omni_runtime STATIC
  src/command_intake.cpp
  src/common_flags.cpp
  src/data_path.cpp
  src/health_reporter.cpp
  src/latency_stats.cpp
  src/logging.cpp
  src/stall_report.cpp
  src/service_main.cpp
  src/source_log.cpp
  src/stop_deadline.cpp
  src/monotonic_clock.cpp)
target_include_directories(omni_runtime PUBLIC include)
target_link_libraries(omni_runtime PUBLIC omni_bus CLI11::CLI11 spdlog::spdlog)
add_library(omni::runtime ALIAS omni_runtime)
