# Benchmarks of the allocator library: time per allocation and attainable-set coverage.
add_executable(omni-bench-allocator allocator_bench.cpp machine_reference.cpp)
target_link_libraries(omni-bench-allocator PRIVATE omni_allocator)
target_compile_definitions(omni-bench-allocator PRIVATE
  OMNI_DEFAULT_VEHICLE="${PROJECT_SOURCE_DIR}/deploy/vehicles/x500-gimbal.yaml")
