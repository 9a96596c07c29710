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
