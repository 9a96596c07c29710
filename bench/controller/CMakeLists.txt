# Time per control update of the controller library (goal <= 5 us).
add_executable(omni-bench-controller controller_bench.cpp)
target_link_libraries(omni-bench-controller PRIVATE omni_controller benchmark::benchmark)
target_compile_definitions(omni-bench-controller PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
