add_library(omni_hal_sim STATIC src/hal_sim_status.cpp)
target_include_directories(omni_hal_sim PUBLIC include)
target_link_libraries(omni_hal_sim PUBLIC omni_msg omni_model)

add_executable(omni-hal-sim main.cpp)
target_link_libraries(omni-hal-sim PRIVATE omni_hal_sim omni_runtime)
install(TARGETS omni-hal-sim)
