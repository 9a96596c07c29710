# Foreign IDL (types other systems define: PX4's px4_msgs, ROS 2 interfaces).
# The same three generators as OmniIdl.cmake, into a tree per set:
#   fastddsgen         -> gen/foreign/<set>/fastdds
#   idlc               -> gen/foreign/<set>/cyclone
#   foreign_idlgen.py  -> gen/foreign/<set>/{types,glue}
# and one library per set, omni_<set>, that a service links to publish and
# subscribe those types through omni::bus::Node. The project's own IDL path
# (OmniIdl.cmake, idlgen.py, the schema hash) is untouched by this.

set(OMNI_FOREIGN_IDLGEN "${PROJECT_SOURCE_DIR}/cmake/foreign_idlgen.py")
include(OmniIdlIncludes)

# omni_foreign_idl(SET name ROOT dir FILES rel... TOP_MODULES mod...)
#   ROOT         the include root of the set's IDL (#include paths are relative to it)
#   TOP_MODULES  the set's outermost IDL modules; the fastddsgen classes are
#                compiled with them renamed so the plain structs keep the IDL names
function(omni_foreign_idl)
  cmake_parse_arguments(ARG "" "SET;ROOT" "FILES;TOP_MODULES" ${ARGN})
  set(out "${PROJECT_BINARY_DIR}/gen/foreign/${ARG_SET}")
  set(abs_files "")
  set(plain_headers "")
  set(fast_sources "")
  set(cyc_sources "")
  # fastddsgen 2.3 also regenerates every included file into the output dir of
  # the file it runs on. Each file is therefore generated into a directory of its
  # own and only its own four files are copied out (if different): no two runs
  # write the same file, and a run never makes another file's outputs newer than
  # its own, which left the set out of date after every build. Each run also has a
  # temporary directory of its own (-t): fastddsgen preprocesses every file it reads
  # into <temp>/<name>.idl.cc, and in the shared /tmp two runs that include the same
  # file read each other's half-written copy (a NullPointerException, "project is null").
  foreach(rel IN LISTS ARG_FILES)
    list(APPEND abs_files "${ARG_ROOT}/${rel}")
    get_filename_component(dir "${rel}" DIRECTORY)
    get_filename_component(stem "${rel}" NAME_WE)
    list(APPEND plain_headers "${out}/types/${dir}/${stem}.hpp")
    omni_idl_includes("${ARG_ROOT}" "${rel}" included)

    set(fdir "${out}/fastdds/${dir}")
    set(wdir "${out}/fastdds-runs/${dir}/${stem}")
    set(own "${stem}.cxx" "${stem}.h" "${stem}PubSubTypes.cxx" "${stem}PubSubTypes.h")
    set(fout "${fdir}/${stem}.cxx" "${fdir}/${stem}PubSubTypes.cxx")
    add_custom_command(
      OUTPUT ${fout} "${fdir}/${stem}.h" "${fdir}/${stem}PubSubTypes.h"
      COMMAND ${CMAKE_COMMAND} -E make_directory "${wdir}/tmp" "${fdir}"
      COMMAND ${FASTDDSGEN} -replace -I "${ARG_ROOT}" -d "${wdir}" -t "${wdir}/tmp" "${rel}"
              > /dev/null
      COMMAND ${CMAKE_COMMAND} -E chdir "${wdir}" ${CMAKE_COMMAND} -E copy_if_different ${own}
              "${fdir}"
      WORKING_DIRECTORY "${ARG_ROOT}"
      DEPENDS "${ARG_ROOT}/${rel}" ${included}
      COMMENT "fastddsgen ${rel}"
      VERBATIM)
    list(APPEND fast_sources ${fout})

    set(cdir "${out}/cyclone")
    set(cout "${cdir}/${dir}/${stem}.c")
    add_custom_command(
      OUTPUT ${cout} "${cdir}/${dir}/${stem}.h"
      COMMAND ${CMAKE_COMMAND} -E make_directory "${cdir}"
      COMMAND ${CYCLONE_IDLC} -b "${ARG_ROOT}" -I "${ARG_ROOT}" -o "${cdir}" "${ARG_ROOT}/${rel}"
      DEPENDS "${ARG_ROOT}/${rel}" ${included}
      COMMENT "idlc ${rel}"
      VERBATIM)
    list(APPEND cyc_sources ${cout})
  endforeach()

  set(glue "${out}/glue")
  add_custom_command(
    OUTPUT ${plain_headers}
      "${out}/types/omni/foreign/${ARG_SET}.hpp"
      "${out}/types/omni/foreign/${ARG_SET}_test_pattern.hpp"
      "${glue}/type_support.cpp" "${glue}/fastdds_convert.cpp" "${glue}/cyclone_convert.cpp"
    COMMAND Python3::Interpreter "${OMNI_FOREIGN_IDLGEN}" --idl-root "${ARG_ROOT}"
            --out "${out}" --set "${ARG_SET}" ${ARG_FILES}
    DEPENDS ${abs_files} "${OMNI_FOREIGN_IDLGEN}" "${OMNI_IDLGEN}"
    COMMENT "foreign_idlgen: ${ARG_SET} plain types and converters"
    VERBATIM)

  set(renames "")
  foreach(top IN LISTS ARG_TOP_MODULES)
    list(APPEND renames "${top}=${top}_fastdds")
  endforeach()
  set_source_files_properties(${fast_sources} PROPERTIES
    COMPILE_DEFINITIONS "${renames}" COMPILE_OPTIONS "-w")
  set_source_files_properties(${cyc_sources} PROPERTIES COMPILE_OPTIONS "-w")

  set(bus_src "${PROJECT_SOURCE_DIR}/lib/bus/src/backends")
  set(lib omni_${ARG_SET})
  add_library(${lib}_fastdds OBJECT ${fast_sources} "${glue}/fastdds_convert.cpp")
  target_include_directories(${lib}_fastdds PRIVATE "${out}/fastdds" "${bus_src}/fastdds"
    "${out}/types")
  target_link_libraries(${lib}_fastdds PUBLIC omni_msg fastrtps fastcdr)

  add_library(${lib}_cyclone OBJECT ${cyc_sources} "${glue}/cyclone_convert.cpp")
  target_include_directories(${lib}_cyclone PRIVATE "${out}/cyclone" "${bus_src}/cyclonedds"
    "${out}/types")
  target_link_libraries(${lib}_cyclone PUBLIC omni_msg CycloneDDS::ddsc)

  add_library(${lib} STATIC "${glue}/type_support.cpp" ${plain_headers})
  target_include_directories(${lib} PUBLIC "${out}/types")
  target_link_libraries(${lib} PUBLIC omni_bus PRIVATE ${lib}_fastdds ${lib}_cyclone)
  add_library(omni::${ARG_SET} ALIAS ${lib})
endfunction()
