add_library(omni_estimator_sim_flight STATIC sim_flight.cpp)
target_include_directories(omni_estimator_sim_flight PUBLIC .)
target_link_libraries(omni_estimator_sim_flight PUBLIC omni_estimator omni_hal_sim)

omni_unit_test(test_estimator_accuracy SOURCES estimator_accuracy_test.cpp
  LIBS omni_estimator_sim_flight)
omni_unit_test(test_estimator_ekf SOURCES error_state_ekf_test.cpp LIBS omni_estimator)
omni_unit_test(test_estimator_filter SOURCES pose_imu_filter_test.cpp LIBS omni_estimator)
omni_unit_test(test_estimator_pipeline SOURCES estimator_pipeline_test.cpp LIBS omni_estimator)

omni_unit_test(test_estimator_process SOURCES estimator_process_test.cpp
  LIBS omni_test_support omni_ros2_msgs omni_runtime LABEL integration TIMEOUT 120)
target_compile_definitions(test_estimator_process PRIVATE
  OMNI_BIN_ESTIMATOR="$<TARGET_FILE:omni-estimator>")
add_dependencies(test_estimator_process omni-estimator)

omni_unit_test(test_estimator_natnet SOURCES natnet_packets_test.cpp LIBS omni_estimator)

# The decoders compiled into the fuzz test itself, with AddressSanitizer, so an out-of-bounds
# read of a datagram aborts the run.
omni_unit_test(test_estimator_natnet_fuzz
  SOURCES natnet_fuzz_test.cpp
    ${PROJECT_SOURCE_DIR}/services/estimator/src/natnet/natnet_packets.cpp
  LIBS omni_msg)
target_include_directories(test_estimator_natnet_fuzz PRIVATE
  ${PROJECT_SOURCE_DIR}/services/estimator/include)
target_compile_options(test_estimator_natnet_fuzz PRIVATE -fsanitize=address -fno-omit-frame-pointer)
target_link_options(test_estimator_natnet_fuzz PRIVATE -fsanitize=address)
omni_unit_test(test_estimator_natnet_decoder SOURCES natnet_decoder_test.cpp LIBS omni_estimator)
omni_unit_test(test_estimator_ros2_pose SOURCES ros2_pose_test.cpp LIBS omni_estimator)
omni_unit_test(test_estimator_datagram_queue SOURCES datagram_queue_test.cpp LIBS omni_estimator)
omni_unit_test(test_estimator_config_file SOURCES estimator_config_file_test.cpp LIBS omni_estimator)
