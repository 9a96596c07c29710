# The control laws flying lib/model's rigid body, the flight-mode machine and
# failsafes on synthetic inputs, trajectories, missions and config files.
omni_unit_test(test_controller
  SOURCES
    closed_loop_step_test.cpp
    failsafe_test.cpp
    flight_modes_test.cpp
    lockstep_gate_test.cpp
    mission_flight_test.cpp
    position_control_test.cpp
    trajectory_mission_test.cpp
  LIBS omni_controller)
target_compile_definitions(test_controller PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

omni_unit_test(test_controller_process SOURCES controller_process_test.cpp
  LIBS omni_test_support omni_runtime LABEL integration TIMEOUT 120)
target_compile_definitions(test_controller_process PRIVATE
  OMNI_BIN_CONTROLLER="$<TARGET_FILE:omni-controller>")
add_dependencies(test_controller_process omni-controller)
