omni_unit_test(test_runtime SOURCES latency_stats_test.cpp common_flags_test.cpp command_ack_test.cpp
  command_intake_test.cpp
  stall_report_test.cpp
  source_log_test.cpp
  stop_deadline_test.cpp
  LIBS omni_runtime)
