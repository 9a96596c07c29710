omni_unit_test(test_bus_executor SOURCES executor_test.cpp LIBS omni_bus)
# Alone: a signal sets the process-wide shutdown flag.
omni_unit_test(test_bus_signals SOURCES signals_test.cpp LIBS omni_bus)
omni_unit_test(test_bus_options SOURCES options_test.cpp fixed_string_test.cpp LIBS omni_bus)
omni_unit_test(test_bus_pubsub SOURCES pubsub_test.cpp LIBS omni_bus omni_test_support)
omni_unit_test(test_bus_discovery SOURCES discovery_scale_test.cpp LIBS omni_bus omni_test_support)
# lib/bus's Fast DDS repair times against a transport that drops datagrams: bare Fast DDS, as
# the times are applied to its QoS, with the backend's one source file that holds them.
omni_unit_test(test_bus_fastdds_repair
  SOURCES fastdds_repair_test.cpp "${PROJECT_SOURCE_DIR}/lib/bus/src/backends/fastdds/repair_times.cpp"
  LIBS omni_wire_fastdds omni_test_support)
target_include_directories(test_bus_fastdds_repair PRIVATE
  "${PROJECT_SOURCE_DIR}/lib/bus/src/backends/fastdds")
target_compile_definitions(test_bus_fastdds_repair PRIVATE
  OMNI_FASTDDS_PROFILE="${PROJECT_SOURCE_DIR}/deploy/dds/fastdds-host.xml")
