cmake_minimum_required(VERSION 3.25)
project(omnirotor VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(OMNI_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(OMNI_BUILD_TESTS "Build the tests" ON)
option(OMNI_BUILD_BENCH "Build the benchmarks" ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")

find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(CycloneDDS 0.10 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
find_program(CYCLONE_IDLC idlc REQUIRED)

add_compile_options(-Wall -Wextra -Werror)
if(OMNI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where binaries look for deploy/ files: the installed share dir first, then
# the source tree they were built from (so a build runs without installing).
set(OMNI_INSTALL_DATADIR "${CMAKE_INSTALL_FULL_DATADIR}/omnirotor")
add_compile_definitions(
  OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OMNI_INSTALL_DATADIR="${OMNI_INSTALL_DATADIR}")

include(OmniIdl)

add_subdirectory(lib/bus)
add_subdirectory(lib/model)
add_subdirectory(lib/runtime)
add_subdirectory(services)
add_subdirectory(tools)

if(OMNI_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(OMNI_BUILD_BENCH)
  add_subdirectory(bench)
endif()

install(DIRECTORY deploy/ DESTINATION "${CMAKE_INSTALL_DATADIR}/omnirotor")
