add_library(omni_ctl STATIC src/command_verbs.cpp src/command_delivery.cpp src/graph_status.cpp src/actuator_test.cpp)
target_include_directories(omni_ctl PUBLIC include)
target_link_libraries(omni_ctl PUBLIC omni_msg PRIVATE spdlog::spdlog)

add_executable(omnictl main.cpp)
target_link_libraries(omnictl PRIVATE omni_ctl omni_runtime)
install(TARGETS omnictl)
