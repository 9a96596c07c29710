# omni-launch: the graph file, its start order and restart policy (testable
# without processes or DDS), and the supervisor that runs them.
add_library(omni_launch_spec STATIC
  src/cpu_list.cpp
  src/graph_file.cpp
  src/start_order.cpp
  src/restart_tracker.cpp
  src/line_prefixer.cpp
  src/overrides.cpp
  src/stop_budget.cpp
  src/binary_search.cpp)
target_include_directories(omni_launch_spec PUBLIC include)
target_link_libraries(omni_launch_spec PUBLIC yaml-cpp PRIVATE omni_model)

# The build tree's service directories, so a build runs its graphs without
# installing; an installed omni-launch finds its siblings first.
set(OMNI_LAUNCH_BUILD_TARGETS omni-estimator omni-controller omni-allocator omni-hal-sim
    omni-hal-px4 omnictl)
set(build_dirs "")
foreach(t IN LISTS OMNI_LAUNCH_BUILD_TARGETS)
  if(TARGET ${t})
    list(APPEND build_dirs "$<TARGET_FILE_DIR:${t}>")
  endif()
endforeach()
list(JOIN build_dirs ":" build_dirs)
target_compile_definitions(omni_launch_spec PRIVATE OMNI_LAUNCH_BUILD_BIN_DIRS="${build_dirs}")

add_library(omni_launch STATIC
  src/child_process.cpp
  src/health_watch.cpp
  src/launcher_child.cpp
  src/service_check.cpp
  src/service_environment.cpp
  src/supervisor.cpp)
target_link_libraries(omni_launch PUBLIC omni_launch_spec omni_bus PRIVATE spdlog::spdlog)

add_executable(omni-launch main.cpp)
target_link_libraries(omni-launch PRIVATE omni_launch omni_runtime)
install(TARGETS omni-launch)
