add_library(omni_hal_sim STATIC
  src/actuator_command_gate.cpp
  src/actuator_test.cpp
  src/disturbance_field.cpp
  src/fallback_lander.cpp
  src/imu_publications.cpp
  src/scenario.cpp
  src/sim_driver.cpp
  src/sim_hal.cpp
  src/step_pairing.cpp
  src/sensors/config_checks.cpp
  src/sensors/frame_clock.cpp
  src/sensors/imu_config.cpp
  src/sensors/imu_model.cpp
  src/sensors/mocap_config.cpp
  src/sensors/mocap_frame_ring.cpp
  src/sensors/mocap_model.cpp
  src/sensors/random_stream.cpp
  src/sensors/triad_noise.cpp
)
target_include_directories(omni_hal_sim PUBLIC include)
target_link_libraries(omni_hal_sim PUBLIC omni_msg omni_model Eigen3::Eigen PRIVATE spdlog::spdlog)

add_executable(omni-hal-sim main.cpp)
target_link_libraries(omni-hal-sim PRIVATE omni_hal_sim omni_runtime)
install(TARGETS omni-hal-sim)
