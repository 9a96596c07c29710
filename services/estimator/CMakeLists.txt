find_package(Threads REQUIRED)

add_library(omni_estimator STATIC
  src/error_state_ekf.cpp
  src/estimator_config_file.cpp
  src/estimator_pipeline.cpp
  src/filter_config.cpp
  src/input_checks.cpp
  src/pose_imu_filter.cpp
  src/ros2_pose.cpp
  src/natnet/datagram_queue.cpp
  src/natnet/motive_frame.cpp
  src/natnet/natnet_client.cpp
  src/natnet/natnet_decoder.cpp
  src/natnet/natnet_packets.cpp)
target_include_directories(omni_estimator PUBLIC include)
target_link_libraries(omni_estimator PUBLIC omni_msg Eigen3::Eigen Threads::Threads PRIVATE omni_model yaml-cpp)

add_executable(omni-estimator main.cpp)
target_link_libraries(omni-estimator PRIVATE omni_estimator omni_runtime omni_ros2_msgs)
install(TARGETS omni-estimator)
