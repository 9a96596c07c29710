omni_unit_test(test_bus_executor SOURCES executor_test.cpp LIBS omni_bus)
# Alone: a signal sets the process-wide shutdown flag.
omni_unit_test(test_bus_signals SOURCES signals_test.cpp LIBS omni_bus)
omni_unit_test(test_bus_options SOURCES options_test.cpp fixed_string_test.cpp LIBS omni_bus)
omni_unit_test(test_bus_pubsub SOURCES pubsub_test.cpp LIBS omni_bus omni_test_support)
omni_unit_test(test_bus_discovery SOURCES discovery_scale_test.cpp LIBS omni_bus omni_test_support)
