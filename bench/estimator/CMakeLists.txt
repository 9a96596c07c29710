# Per-IMU propagation and per-mocap-update cost of the estimator library (issue 4 goals).
add_executable(omni-bench-estimator estimator_step.cpp)
target_link_libraries(omni-bench-estimator PRIVATE omni_estimator benchmark::benchmark)
