# Sensor models of hal-sim: IMU and emulated OptiTrack, with their random streams and configs.
omni_unit_test(test_hal_sim_sensors
  SOURCES
    frame_clock_test.cpp
    imu_model_test.cpp
    mocap_determinism_test.cpp
    mocap_dropout_test.cpp
    mocap_noise_test.cpp
    mocap_timing_test.cpp
    random_stream_test.cpp
    sensor_config_test.cpp
  LIBS omni_hal_sim)
