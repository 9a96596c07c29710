add_library(omni_test_support STATIC support/domain_lease.cpp support/process.cpp)
target_include_directories(omni_test_support PUBLIC support)
target_link_libraries(omni_test_support PUBLIC omni_bus PRIVATE omni_launch)

# Each TEST is its own ctest entry and process, so a test's domain lease and
# any process-wide state (signal flags, DDS factories) stay its own.
#
# SERIAL: the test flies a graph on the wall clock (real-time watchdogs, trip times, soft
# landings), so ctest runs it alone; beside another graph on a 2-core CI machine its timing
# would measure the neighbour.
# GRAPH: the test runs a whole lockstep graph (five or more processes, each a DDS
# participant). One such graph at a time: two of them on 2 cores, plus the build's
# leftovers, stalled a step for seconds in CI. Unit tests still run beside it.
function(omni_unit_test name)
  cmake_parse_arguments(ARG "SERIAL;GRAPH" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  set(serial FALSE)
  if(ARG_SERIAL)
    set(serial TRUE)
  endif()
  set(lock "")
  if(ARG_GRAPH)
    set(lock RESOURCE_LOCK graph)
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 30
    PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT} RUN_SERIAL ${serial} ${lock})
endfunction()

add_subdirectory(unit)
add_subdirectory(interop)
add_subdirectory(integration)
add_subdirectory(launch)
add_subdirectory(px4)
