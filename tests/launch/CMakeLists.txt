omni_unit_test(test_launch_spec
  SOURCES graph_file_test.cpp start_order_test.cpp restart_tracker_test.cpp
          line_prefixer_test.cpp overrides_test.cpp cpu_list_test.cpp stop_budget_test.cpp
  LIBS omni_launch_spec)

# omni-launch with the real services on real DDS.
omni_unit_test(test_launch_graph
  SOURCES launch_graph_test.cpp launch_restart_test.cpp launch_errors_test.cpp
  LIBS omni_test_support omni_launch_spec
  LABEL integration TIMEOUT 180)
target_compile_definitions(test_launch_graph PRIVATE
  OMNI_BIN_LAUNCH="$<TARGET_FILE:omni-launch>"
  OMNI_BIN_OMNICTL="$<TARGET_FILE:omnictl>")
add_dependencies(test_launch_graph
  omni-launch omni-estimator omni-controller omni-allocator omni-hal-sim omnictl)

# The companion deployment's units and installer.
omni_unit_test(test_launch_companion
  SOURCES systemd_units_test.cpp
  LIBS omni_test_support)
target_compile_definitions(test_launch_companion PRIVATE
  OMNI_BIN_ESTIMATOR="$<TARGET_FILE:omni-estimator>"
  OMNI_BIN_CONTROLLER="$<TARGET_FILE:omni-controller>"
  OMNI_BIN_ALLOCATOR="$<TARGET_FILE:omni-allocator>"
  OMNI_BIN_HAL_SIM="$<TARGET_FILE:omni-hal-sim>")
add_dependencies(test_launch_companion omni-estimator omni-controller omni-allocator omni-hal-sim)

# Starting a child: what it inherits.
omni_unit_test(test_launch_child
  SOURCES child_process_test.cpp service_environment_test.cpp launcher_child_test.cpp
  LIBS omni_launch)
