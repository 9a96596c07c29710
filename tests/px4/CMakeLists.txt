# issue 8: the PX4 link. Wire types (conformance against the .msg files,
# interop of the foreign types), then omni-hal-px4's logic, then omni-hal-px4
# against the PX4 emulator as real processes.
omni_unit_test(test_px4_idl_conformance SOURCES px4_idl_conformance_test.cpp)
omni_unit_test(test_px4_foreign_interop SOURCES foreign_interop_test.cpp
  LIBS omni_px4_msgs omni_ros2_msgs omni_test_support LABEL interop)
omni_unit_test(test_hal_px4_logic SOURCES actuator_mapping_test.cpp battery_monitor_test.cpp
  offboard_link_test.cpp px4_clock_test.cpp
  px4_input_checks_test.cpp
  LIBS omni_hal_px4)

# The PX4 side of the bridge, for tests only (not installed).
add_executable(omni-px4-emulator px4_emulator.cpp)
target_link_libraries(omni-px4-emulator PRIVATE omni_hal_px4 omni_runtime)

omni_unit_test(test_hal_px4_emulator SOURCES hal_px4_emulator_test.cpp hal_px4_lockstep_test.cpp
  LIBS omni_hal_px4 omni_test_support LABEL integration TIMEOUT 180 SERIAL)
target_compile_definitions(test_hal_px4_emulator PRIVATE
  OMNI_BIN_HAL_PX4="$<TARGET_FILE:omni-hal-px4>"
  OMNI_BIN_PX4_EMULATOR="$<TARGET_FILE:omni-px4-emulator>")
add_dependencies(test_hal_px4_emulator omni-hal-px4 omni-px4-emulator)

# The whole graph through omni-hal-px4 and the emulator, flown by omni-fly.
omni_unit_test(test_px4_emulated_flight SOURCES px4_flight_test.cpp
  LIBS omni_test_support yaml-cpp LABEL integration TIMEOUT 900 GRAPH)
target_compile_definitions(test_px4_emulated_flight PRIVATE
  OMNI_BIN_FLY="$<TARGET_FILE:omni-fly>"
  OMNI_EMULATOR_DIR="$<TARGET_FILE_DIR:omni-px4-emulator>"
  OMNI_PX4_GRAPH="${CMAKE_SOURCE_DIR}/deploy/graphs/px4-emulated.yaml")
add_dependencies(test_px4_emulated_flight omni-fly omni-launch omni-estimator omni-controller
  omni-allocator omni-hal-px4 omni-px4-emulator)

# omnictl actuator-test: its request and refusals, then through omni-hal-px4 to the emulator.
omni_unit_test(test_px4_actuator_test SOURCES actuator_test_cli_test.cpp
  LIBS omni_ctl omni_test_support LABEL integration TIMEOUT 180)
target_compile_definitions(test_px4_actuator_test PRIVATE
  OMNI_BIN_OMNICTL="$<TARGET_FILE:omnictl>"
  OMNI_BIN_HAL_PX4="$<TARGET_FILE:omni-hal-px4>"
  OMNI_BIN_PX4_EMULATOR="$<TARGET_FILE:omni-px4-emulator>")
add_dependencies(test_px4_actuator_test omnictl omni-hal-px4 omni-px4-emulator)
