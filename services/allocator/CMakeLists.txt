add_library(omni_allocator STATIC
  src/allocation_model.cpp
  src/allocator_config.cpp
  src/allocator_pipeline.cpp
  src/allocator_registry.cpp
  src/constrained_allocator.cpp
  src/lateral_envelope.cpp
  src/null_space_basis.cpp
  src/polytope_least_squares.cpp
  src/pseudo_inverse_allocator.cpp
  src/wrench_check.cpp
)
target_include_directories(omni_allocator PUBLIC include)
target_link_libraries(omni_allocator PUBLIC omni_msg omni_model Eigen3::Eigen PRIVATE yaml-cpp)

add_executable(omni-allocator main.cpp)
target_link_libraries(omni-allocator PRIVATE omni_allocator omni_runtime)
install(TARGETS omni-allocator)

# The same service built as if from other IDL: its schema hash is the drifted
# one (the object file wins over the archive member at link time). Only the
# schema-drift integration test runs it.
if(OMNI_BUILD_TESTS)
  add_executable(omni-allocator-drift main.cpp $<TARGET_OBJECTS:omni_schema_drift>)
  target_link_libraries(omni-allocator-drift PRIVATE omni_allocator omni_runtime)
endif()
