add_executable(test_model_vehicle
  vehicle_bad_fixtures_test.cpp
  vehicle_deployed_files_test.cpp
  vehicle_file_error_test.cpp
  vehicle_yaml_variants_test.cpp
)
target_link_libraries(test_model_vehicle PRIVATE omni_model GTest::gtest_main)
# The tests read deploy/vehicles/ and tests/data/vehicles/ from the source tree.
target_compile_definitions(test_model_vehicle PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_model_vehicle PROPERTIES LABELS unit)

# Geometry, effectiveness, rigid-body dynamics, actuators, ground contact and the simulator core.
omni_unit_test(test_model_physics
  SOURCES
    actuator_model_test.cpp
    effectiveness_matrix_test.cpp
    effectiveness_paper_test.cpp
    ground_contact_test.cpp
    rigid_body_dynamics_test.cpp
    rotor_geometry_test.cpp
    simulator_core_test.cpp
  LIBS omni_model
)
