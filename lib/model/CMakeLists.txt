# omni_model: the vehicle description (file loader and its validation). Geometry, effectiveness
# and rigid-body dynamics are built on top of it here as well.
add_library(omni_model STATIC
  src/actuator_model.cpp
  src/body_parser.cpp
  src/effectiveness_matrix.cpp
  src/field_reader.cpp
  src/ground_contact.cpp
  src/rigid_body_dynamics.cpp
  src/rotor_force_split.cpp
  src/rotor_geometry.cpp
  src/rotor_parser.cpp
  src/rotor_wrench_map.cpp
  src/simulator_core.cpp
  src/thrust_attitude.cpp
  src/vehicle_file_error.cpp
  src/vehicle_parser.cpp
  src/vehicle_spec.cpp
  src/yaml_document.cpp
)
add_library(omni::model ALIAS omni_model)

target_include_directories(omni_model
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
)
target_compile_features(omni_model PUBLIC cxx_std_20)
# yaml-cpp is public because field_reader.hpp, shared by every config parser, takes its nodes.
target_link_libraries(omni_model
  PUBLIC Eigen3::Eigen yaml-cpp
)
