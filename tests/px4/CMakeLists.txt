# issue 8: the PX4 link. Wire types (conformance against the .msg files,
# interop of the foreign types), then omni-hal-px4's logic, then omni-hal-px4
# against the PX4 emulator as real processes.
omni_unit_test(test_px4_idl_conformance SOURCES px4_idl_conformance_test.cpp)
omni_unit_test(test_px4_foreign_interop SOURCES foreign_interop_test.cpp
  LIBS omni_px4_msgs omni_ros2_msgs omni_test_support LABEL interop)
omni_unit_test(test_hal_px4_logic SOURCES actuator_mapping_test.cpp offboard_link_test.cpp
  px4_input_checks_test.cpp
  LIBS omni_hal_px4)

# The PX4 side of the bridge, for tests only (not installed).
add_executable(omni-px4-emulator px4_emulator.cpp)
target_link_libraries(omni-px4-emulator PRIVATE omni_hal_px4 omni_runtime)

omni_unit_test(test_hal_px4_emulator SOURCES hal_px4_emulator_test.cpp
  LIBS omni_hal_px4 omni_test_support LABEL integration TIMEOUT 180)
target_compile_definitions(test_hal_px4_emulator PRIVATE
  OMNI_BIN_HAL_PX4="$<TARGET_FILE:omni-hal-px4>"
  OMNI_BIN_PX4_EMULATOR="$<TARGET_FILE:omni-px4-emulator>")
add_dependencies(test_hal_px4_emulator omni-hal-px4 omni-px4-emulator)
