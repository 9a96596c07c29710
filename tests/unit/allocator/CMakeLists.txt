omni_unit_test(test_allocator_pipeline SOURCES allocator_pipeline_test.cpp allocator_fault_test.cpp
  LIBS omni_allocator)
omni_unit_test(test_allocator_pseudo_inverse SOURCES pseudo_inverse_allocator_test.cpp LIBS omni_allocator)
omni_unit_test(test_allocator_constrained SOURCES constrained_allocator_test.cpp LIBS omni_allocator)
omni_unit_test(test_allocator_conventional SOURCES conventional_allocator_test.cpp LIBS omni_allocator)
omni_unit_test(test_allocator_config SOURCES allocator_config_test.cpp LIBS omni_allocator)

# The service as a process on real DDS.
omni_unit_test(test_allocator_service SOURCES allocator_service_test.cpp
  LIBS omni_allocator omni_bus omni_test_support LABEL integration TIMEOUT 120)
target_compile_definitions(test_allocator_service PRIVATE
  OMNI_BIN_ALLOCATOR="$<TARGET_FILE:omni-allocator>")
add_dependencies(test_allocator_service omni-allocator)

# The fast active-set solver against the first, slow one kept as an oracle.
omni_unit_test(test_allocator_solver_oracle
  SOURCES constrained_solver_oracle_test.cpp reference_least_squares.cpp LIBS omni_allocator
  TIMEOUT 300)
