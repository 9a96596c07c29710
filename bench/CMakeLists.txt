# Benchmarks: each prints JSON; bench/run.sh runs them beside their raw
# references in one go and writes build/<preset>/bench/results.json.
add_executable(omni-bench-bus bus_latency.cpp latency_summary.cpp)
target_link_libraries(omni-bench-bus PRIVATE omni_runtime)

# The floor for Fast DDS: a bare ping-pong on the fastddsgen type, echoing in
# the listener, with the same host-only profile and no lib/bus in between.
add_executable(omni-bench-fastdds-raw fastdds_raw_latency.cpp latency_summary.cpp)
target_link_libraries(omni-bench-fastdds-raw PRIVATE omni_wire_fastdds CLI11::CLI11)
target_compile_definitions(omni-bench-fastdds-raw PRIVATE
  OMNI_FASTDDS_PROFILE="${PROJECT_SOURCE_DIR}/deploy/dds/fastdds-host.xml")

find_package(benchmark REQUIRED)
add_executable(omni-bench-physics physics_step.cpp)
target_link_libraries(omni-bench-physics PRIVATE omni_model benchmark::benchmark)
add_subdirectory(allocator)
add_subdirectory(estimator)
add_subdirectory(controller)

add_executable(omni-bench-sim-step sim_step.cpp)
target_link_libraries(omni-bench-sim-step PRIVATE omni_hal_sim benchmark::benchmark)

# Lockstep through DDS: this tool answers every imu of a running omni-hal-sim --lockstep at
# once, as the fastest possible pipeline would, and reports the realtime factor it reached.
add_executable(omni-bench-sim-echo sim_echo.cpp)
target_link_libraries(omni-bench-sim-echo PRIVATE omni_runtime CLI11::CLI11)
