omni_unit_test(test_fly SOURCES flight_metrics_test.cpp csv_writer_test.cpp mission_watch_test.cpp report_json_test.cpp LIBS omni_fly yaml-cpp)
