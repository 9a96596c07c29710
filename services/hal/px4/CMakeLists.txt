add_library(omni_hal_px4 STATIC
  src/actuator_mapping.cpp
  src/battery_monitor.cpp
  src/hal_px4_service.cpp
  src/offboard_link.cpp
  src/px4_input_checks.cpp
  src/px4_clock.cpp
  src/px4_plausibility.cpp
)
target_include_directories(omni_hal_px4 PUBLIC include)
target_link_libraries(omni_hal_px4
  PUBLIC omni_msg omni_model omni_px4_msgs omni_bus omni_runtime omni_hal_sim
  PRIVATE spdlog::spdlog)

add_executable(omni-hal-px4 main.cpp)
target_link_libraries(omni-hal-px4 PRIVATE omni_hal_px4 omni_estimator omni_runtime)
install(TARGETS omni-hal-px4)
