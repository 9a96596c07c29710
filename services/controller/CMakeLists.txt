add_library(omni_controller STATIC src/controller_pipeline.cpp)
target_include_directories(omni_controller PUBLIC include)
target_link_libraries(omni_controller PUBLIC omni_msg)

add_executable(omni-controller main.cpp)
target_link_libraries(omni-controller PRIVATE omni_controller omni_runtime)
install(TARGETS omni-controller)
