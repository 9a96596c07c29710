omni_unit_test(test_hal_sim_gate SOURCES hal_sim_gate_test.cpp LIBS omni_hal_sim)
omni_unit_test(test_hal_sim_fallback SOURCES fallback_lander_test.cpp LIBS omni_hal_sim)
omni_unit_test(test_hal_sim_core
  SOURCES sim_hal_test.cpp sim_actuator_test_test.cpp sim_driver_test.cpp scenario_test.cpp
    imu_publications_test.cpp
  LIBS omni_hal_sim)
