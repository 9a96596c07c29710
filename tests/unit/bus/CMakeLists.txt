omni_unit_test(test_bus_executor SOURCES executor_test.cpp LIBS omni_bus)
# Alone: a signal sets the process-wide shutdown flag.
omni_unit_test(test_bus_signals SOURCES signals_test.cpp LIBS omni_bus)
omni_unit_test(test_bus_options SOURCES options_test.cpp fixed_string_test.cpp qos_test.cpp repeat_filter_test.cpp stamp_order_test.cpp clock_handover_test.cpp missed_step_test.cpp LIBS omni_bus)
omni_unit_test(test_bus_pubsub SOURCES pubsub_test.cpp LIBS omni_bus omni_test_support)
# A foreign Fast DDS writer sending bytes that will not decode, against a lib/bus node.
omni_unit_test(test_bus_fastdds_undecodable SOURCES fastdds_undecodable_test.cpp
  LIBS omni_wire_fastdds omni_bus omni_test_support)
omni_unit_test(test_bus_discovery SOURCES discovery_scale_test.cpp LIBS omni_bus omni_test_support)
# lib/bus's Fast DDS repair times against a transport that drops datagrams: bare Fast DDS
# endpoints, with the QoS lib/bus's backend gives its own (endpoint_qos.hpp). Beside a flight it would measure the
# flight's stalls, so not with one.
omni_unit_test(test_bus_fastdds_repair GRAPH SOURCES fastdds_repair_test.cpp
  LIBS omni_fastdds_qos omni_wire_fastdds omni_bus omni_test_support)
target_compile_definitions(test_bus_fastdds_repair PRIVATE
  OMNI_FASTDDS_PROFILE="${PROJECT_SOURCE_DIR}/deploy/dds/fastdds-host.xml")
