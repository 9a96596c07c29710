file(GLOB_RECURSE OMNI_IDL_FILES RELATIVE "${OMNI_IDL_ROOT}" CONFIGURE_DEPENDS
     "${OMNI_IDL_ROOT}/omni/*.idl")
list(SORT OMNI_IDL_FILES)
omni_generate_idl(FILES ${OMNI_IDL_FILES})

# Plain message types and the schema hash: what services see of the contract.
add_library(omni_msg STATIC ${OMNI_GEN_SCHEMA_SOURCE} ${OMNI_GEN_PLAIN_HEADERS})
target_include_directories(omni_msg PUBLIC
  "${PROJECT_SOURCE_DIR}/lib/msg/include" "${OMNI_GEN_TYPES_DIR}"
  "${CMAKE_CURRENT_SOURCE_DIR}/include")
add_library(omni::msg ALIAS omni_msg)

add_library(omni_schema_drift OBJECT ${OMNI_GEN_DRIFT_SCHEMA_SOURCE})
target_include_directories(omni_schema_drift PRIVATE "${PROJECT_SOURCE_DIR}/lib/msg/include")

# Generated wire code is not ours to keep warning-free.
set_source_files_properties(${OMNI_GEN_FASTDDS_SOURCES} ${OMNI_GEN_CYCLONE_SOURCES}
  PROPERTIES COMPILE_OPTIONS "-w")

# Fast DDS backend. fastddsgen's classes are compiled with the IDL's top
# module renamed, so the plain structs keep the names omni::msg::X; the
# registered DDS type name stays "omni::msg::X".
# The fastddsgen classes alone, also used by the raw Fast DDS benchmark.
add_library(omni_wire_fastdds OBJECT ${OMNI_GEN_FASTDDS_SOURCES} ${OMNI_GEN_FASTDDS_HEADERS})
set_source_files_properties(${OMNI_GEN_FASTDDS_SOURCES}
  PROPERTIES COMPILE_DEFINITIONS "omni=omni_fastdds")
target_include_directories(omni_wire_fastdds PUBLIC "${OMNI_GEN_FASTDDS_DIR}")
target_link_libraries(omni_wire_fastdds PUBLIC fastrtps fastcdr)

# lib/bus's QoS in Fast DDS's terms, with the repair times of reliable streams: also taken by
# the bare Fast DDS reference (bench/) and by the test that drops datagrams against them.
add_library(omni_fastdds_qos STATIC
  src/backends/fastdds/endpoint_qos.cpp
  src/backends/fastdds/repair_times.cpp)
target_include_directories(omni_fastdds_qos PUBLIC
  src/backends/fastdds "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(omni_fastdds_qos PUBLIC fastrtps)

add_library(omni_bus_fastdds OBJECT
  "${OMNI_GEN_GLUE_DIR}/fastdds_convert.cpp"
  src/backends/fastdds/guarded_type.cpp
  src/backends/fastdds/participant.cpp)
target_include_directories(omni_bus_fastdds PRIVATE src/backends/fastdds)
target_link_libraries(omni_bus_fastdds PUBLIC omni_msg omni_wire_fastdds omni_fastdds_qos
  spdlog::spdlog)

add_library(omni_bus_cyclone OBJECT
  ${OMNI_GEN_CYCLONE_SOURCES}
  "${OMNI_GEN_GLUE_DIR}/cyclone_convert.cpp"
  src/backends/cyclonedds/participant.cpp)
target_include_directories(omni_bus_cyclone PRIVATE
  "${OMNI_GEN_CYCLONE_DIR}" src/backends/cyclonedds)
target_link_libraries(omni_bus_cyclone PUBLIC omni_msg CycloneDDS::ddsc spdlog::spdlog)

add_library(omni_bus STATIC
  src/executor.cpp
  src/foreign_topic.cpp
  src/node.cpp
  src/options.cpp
  src/profile_path.cpp
  src/signals.cpp
  "${OMNI_GEN_GLUE_DIR}/type_support.cpp")
target_compile_definitions(omni_bus PRIVATE
  OMNI_DDS_PROFILE_SOURCE_DIR="${PROJECT_SOURCE_DIR}/deploy/dds"
  OMNI_DDS_PROFILE_INSTALL_DIR="${OMNI_INSTALL_DATADIR}/dds")
target_include_directories(omni_bus PUBLIC include)
target_link_libraries(omni_bus
  PUBLIC omni_msg spdlog::spdlog
  PRIVATE omni_wire_fastdds omni_bus_fastdds omni_bus_cyclone)
add_library(omni::bus ALIAS omni_bus)

# Foreign types: PX4's px4_msgs (uXRCE-DDS bridge) and the ROS 2 interfaces
# the graph reads without ROS. Declared as omni::bus::ForeignTopic.
include(OmniForeignIdl)
file(GLOB OMNI_PX4_IDL_FILES RELATIVE "${OMNI_IDL_ROOT}" CONFIGURE_DEPENDS
     "${OMNI_IDL_ROOT}/px4_msgs/msg/*.idl")
list(SORT OMNI_PX4_IDL_FILES)
omni_foreign_idl(SET px4_msgs ROOT "${OMNI_IDL_ROOT}" FILES ${OMNI_PX4_IDL_FILES}
                 TOP_MODULES px4_msgs)
file(GLOB_RECURSE OMNI_ROS2_IDL_FILES RELATIVE "${OMNI_IDL_ROOT}/ros2" CONFIGURE_DEPENDS
     "${OMNI_IDL_ROOT}/ros2/*.idl")
list(SORT OMNI_ROS2_IDL_FILES)
omni_foreign_idl(SET ros2_msgs ROOT "${OMNI_IDL_ROOT}/ros2" FILES ${OMNI_ROS2_IDL_FILES}
                 TOP_MODULES builtin_interfaces std_msgs geometry_msgs)
