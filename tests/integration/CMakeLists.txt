# Where graph_fixture.hpp finds the service processes.
function(omni_graph_binaries target)
  target_compile_definitions(${target} PRIVATE
    OMNI_BIN_ESTIMATOR="$<TARGET_FILE:omni-estimator>"
    OMNI_BIN_CONTROLLER="$<TARGET_FILE:omni-controller>"
    OMNI_BIN_ALLOCATOR="$<TARGET_FILE:omni-allocator>"
    OMNI_BIN_ALLOCATOR_DRIFT="$<TARGET_FILE:omni-allocator-drift>"
    OMNI_BIN_HAL_SIM="$<TARGET_FILE:omni-hal-sim>"
    OMNI_BIN_OMNICTL="$<TARGET_FILE:omnictl>")
endfunction()

omni_unit_test(test_integration_graph
  SOURCES graph_health_test.cpp service_flags_test.cpp
  LIBS omni_test_support
  LABEL integration TIMEOUT 180)
omni_graph_binaries(test_integration_graph)
# The processes under test must be built before the test runs.
add_dependencies(test_integration_graph
  omni-estimator omni-controller omni-allocator omni-allocator-drift omni-hal-sim omnictl)

# Armed on the wall clock: the HAL's 50 ms command watchdog must not trip beside other flights.
omni_unit_test(test_integration_bad_input
  SOURCES bad_input_test.cpp
  LIBS omni_test_support omni_runtime
  LABEL integration TIMEOUT 300 SERIAL)
omni_graph_binaries(test_integration_bad_input)
add_dependencies(test_integration_bad_input
  omni-estimator omni-controller omni-allocator omni-hal-sim)

omni_unit_test(test_integration_hal_sim
  SOURCES hal_sim_test.cpp
  LIBS omni_test_support omni_model
  LABEL integration TIMEOUT 180 SERIAL)
omni_graph_binaries(test_integration_hal_sim)
add_dependencies(test_integration_hal_sim omni-hal-sim)

omni_unit_test(test_integration_fly
  SOURCES fly_test.cpp
  LIBS omni_test_support yaml-cpp
  LABEL integration TIMEOUT 900 GRAPH)
target_compile_definitions(test_integration_fly PRIVATE OMNI_BIN_FLY="$<TARGET_FILE:omni-fly>")
add_dependencies(test_integration_fly omni-fly omni-launch omni-estimator omni-controller
  omni-allocator omni-hal-sim)

omni_unit_test(test_integration_hal_swap
  SOURCES hal_swap_test.cpp
  LIBS omni_test_support yaml-cpp
  LABEL integration TIMEOUT 1200 GRAPH)
target_compile_definitions(test_integration_hal_swap PRIVATE
  OMNI_BIN_LAUNCH="$<TARGET_FILE:omni-launch>"
  OMNI_BIN_FLY="$<TARGET_FILE:omni-fly>"
  OMNI_BIN_OMNICTL="$<TARGET_FILE:omnictl>"
  OMNI_BIN_HAL_SIM="$<TARGET_FILE:omni-hal-sim>"
  OMNI_BIN_HAL_PX4="$<TARGET_FILE:omni-hal-px4>"
  OMNI_BIN_PX4_EMULATOR="$<TARGET_FILE:omni-px4-emulator>"
  OMNI_SIM_GRAPH="${CMAKE_SOURCE_DIR}/deploy/graphs/sim.yaml")
add_dependencies(test_integration_hal_swap omni-fly omni-launch omnictl omni-estimator
  omni-controller omni-allocator omni-hal-sim omni-hal-px4 omni-px4-emulator)

omni_unit_test(test_integration_crash_recovery
  SOURCES crash_recovery_test.cpp
  LIBS omni_test_support omni_runtime
  LABEL integration TIMEOUT 300 SERIAL)
target_compile_definitions(test_integration_crash_recovery PRIVATE
  OMNI_BIN_LAUNCH="$<TARGET_FILE:omni-launch>"
  OMNI_SIM_GRAPH="${CMAKE_SOURCE_DIR}/deploy/graphs/sim.yaml")
add_dependencies(test_integration_crash_recovery omni-launch omni-estimator omni-controller
  omni-allocator omni-hal-sim)

omni_unit_test(test_integration_second_service
  SOURCES second_service_test.cpp
  LIBS omni_test_support omni_runtime
  LABEL integration TIMEOUT 180 SERIAL)
target_compile_definitions(test_integration_second_service PRIVATE
  OMNI_BIN_LAUNCH="$<TARGET_FILE:omni-launch>"
  OMNI_BIN_HAL_SIM="$<TARGET_FILE:omni-hal-sim>"
  OMNI_BIN_CONTROLLER="$<TARGET_FILE:omni-controller>"
  OMNI_BIN_ESTIMATOR="$<TARGET_FILE:omni-estimator>"
  OMNI_BIN_ALLOCATOR="$<TARGET_FILE:omni-allocator>"
  OMNI_SIM_GRAPH="${CMAKE_SOURCE_DIR}/deploy/graphs/sim.yaml")
add_dependencies(test_integration_second_service omni-launch omni-estimator omni-controller
  omni-allocator omni-hal-sim)
