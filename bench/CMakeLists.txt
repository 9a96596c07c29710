# Benchmarks: each prints JSON; bench/run.sh runs them beside their raw
# references in one go and writes build/<preset>/bench/results.json.
add_executable(omni-bench-bus bus_latency.cpp latency_summary.cpp)
target_link_libraries(omni-bench-bus PRIVATE omni_runtime)

# The floor for Fast DDS: a bare ping-pong on the fastddsgen type, echoing in
# the listener, with the same host-only profile and no lib/bus in between.
add_executable(omni-bench-fastdds-raw fastdds_raw_latency.cpp latency_summary.cpp)
target_link_libraries(omni-bench-fastdds-raw PRIVATE omni_wire_fastdds omni_fastdds_qos
  CLI11::CLI11)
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

# The whole graph through omni-launch, armed and hovering: end-to-end latency and CPU in real
# time, the realtime factor in lockstep. It reads the HAL's own figures, no pipeline topic.
add_executable(omni-bench-graph graph_bench.cpp)
target_link_libraries(omni-bench-graph PRIVATE omni_runtime omni_launch CLI11::CLI11)
target_compile_definitions(omni-bench-graph PRIVATE
  OMNI_LAUNCH_BUILD_PATH="$<TARGET_FILE:omni-launch>"
  OMNI_SIM_GRAPH="${PROJECT_SOURCE_DIR}/deploy/graphs/sim.yaml")
# The graph it launches is the build tree's; build it too.
add_dependencies(omni-bench-graph omni-launch omni-estimator omni-controller omni-allocator
  omni-hal-sim)

# omni-hal-px4's added latency, beside a running omni-hal-px4 and omni-px4-emulator (run.sh).
add_executable(omni-bench-hal-px4 hal_px4_latency.cpp)
target_link_libraries(omni-bench-hal-px4 PRIVATE omni_hal_px4 omni_runtime CLI11::CLI11)
