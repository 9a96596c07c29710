add_library(omni_controller STATIC
  src/attitude_control.cpp
  src/cascade.cpp
  src/controller.cpp
  src/controller_config.cpp
  src/input_checks.cpp
  src/lockstep_gate.cpp
  src/jerk_limited_segment.cpp
  src/mission.cpp
  src/position_control.cpp
  src/rate_control.cpp
  src/vehicle_limits.cpp
)
target_include_directories(omni_controller PUBLIC include)
target_link_libraries(omni_controller PUBLIC omni_msg omni_model yaml-cpp spdlog::spdlog)

add_executable(omni-controller main.cpp)
target_link_libraries(omni-controller PRIVATE omni_controller omni_runtime)
install(TARGETS omni-controller)
