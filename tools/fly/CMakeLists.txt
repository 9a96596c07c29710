# omni-fly: the scripted flight (graph, commands, recording, metrics, plots).
add_library(omni_fly STATIC
  src/flight_metrics.cpp
  src/fly_session.cpp
  src/graph_roles.cpp
  src/interrupt.cpp
  src/mission_watch.cpp
  src/plots.cpp
  src/compare.cpp)
target_include_directories(omni_fly PUBLIC include PRIVATE src)
target_link_libraries(omni_fly PUBLIC omni_msg omni_model PRIVATE omni_bus omni_runtime omni_launch yaml-cpp
  spdlog::spdlog)

add_executable(omni-fly main.cpp)
target_link_libraries(omni-fly PRIVATE omni_fly omni_runtime CLI11::CLI11)
target_compile_definitions(omni-fly PRIVATE
  OMNI_LAUNCH_BUILD_PATH="$<TARGET_FILE:omni-launch>")
add_dependencies(omni-fly omni-launch)
install(TARGETS omni-fly)
