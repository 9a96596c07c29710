omni_unit_test(test_ctl_graph_status SOURCES graph_status_test.cpp LIBS omni_ctl)
omni_unit_test(test_ctl_command_verbs SOURCES command_verbs_test.cpp LIBS omni_ctl)
omni_unit_test(test_ctl_command_delivery SOURCES command_delivery_test.cpp LIBS omni_ctl)

omni_unit_test(test_ctl_commands
  SOURCES omnictl_commands_test.cpp
  LIBS omni_test_support omni_runtime
  LABEL integration TIMEOUT 120)
target_compile_definitions(test_ctl_commands PRIVATE
  OMNI_BIN_CONTROLLER="$<TARGET_FILE:omni-controller>"
  OMNI_BIN_OMNICTL="$<TARGET_FILE:omnictl>")
add_dependencies(test_ctl_commands omni-controller omnictl)
