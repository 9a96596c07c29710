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
