# omni-envelope: the attainable lateral acceleration of each allocator (docs/allocation.md).
add_executable(omni-envelope main.cpp envelope_plot.cpp)
target_link_libraries(omni-envelope PRIVATE omni_allocator CLI11::CLI11 fmt::fmt)
target_compile_definitions(omni-envelope PRIVATE
  OMNI_DEFAULT_VEHICLE="${PROJECT_SOURCE_DIR}/deploy/vehicles/x500-gimbal.yaml")
install(TARGETS omni-envelope)
