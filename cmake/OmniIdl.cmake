# IDL code generation. From the same IDL files:
#   fastddsgen -> Fast DDS C++ types    (build/gen/fastdds, backend-private)
#   idlc       -> Cyclone DDS C types   (build/gen/cyclone, backend-private)
#   idlgen.py  -> plain C++ structs, converters, schema hash (build/gen/omni)
# The generators write headers of the same names (omni/msg/x.h), so each tree
# is only ever on the include path of its own backend library.

set(OMNI_IDL_ROOT "${PROJECT_SOURCE_DIR}/idl")
set(OMNI_GEN_DIR "${PROJECT_BINARY_DIR}/gen")
set(OMNI_IDLGEN "${PROJECT_SOURCE_DIR}/cmake/idlgen.py")
include(OmniIdlIncludes)

function(omni_generate_idl)
  cmake_parse_arguments(ARG "" "" "FILES" ${ARGN})
  set(abs_files "")
  set(plain_headers "")
  set(fast_sources "")
  set(fast_headers "")
  set(cyc_sources "")
  foreach(rel IN LISTS ARG_FILES)
    list(APPEND abs_files "${OMNI_IDL_ROOT}/${rel}")
    get_filename_component(dir "${rel}" DIRECTORY)
    get_filename_component(stem "${rel}" NAME_WE)
    list(APPEND plain_headers "${OMNI_GEN_DIR}/omni/types/${dir}/${stem}.hpp")
    omni_idl_includes("${OMNI_IDL_ROOT}" "${rel}" included)

    # Each run in a directory of its own, copying out only its own files, for the reasons
    # OmniForeignIdl.cmake gives; and with a temporary directory of its own, since fastddsgen
    # preprocesses every file it reads, included ones too, into <temp>/<name>.idl.cc, and two
    # runs reading the same include in the default /tmp read each other's half-written copy.
    set(fdir "${OMNI_GEN_DIR}/fastdds/${dir}")
    set(wdir "${OMNI_GEN_DIR}/fastdds-runs/${dir}/${stem}")
    set(own "${stem}.cxx" "${stem}.h" "${stem}PubSubTypes.cxx" "${stem}PubSubTypes.h")
    set(fout "${fdir}/${stem}.cxx" "${fdir}/${stem}PubSubTypes.cxx")
    set(fhdr "${fdir}/${stem}.h" "${fdir}/${stem}PubSubTypes.h")
    add_custom_command(
      OUTPUT ${fout} ${fhdr}
      COMMAND ${CMAKE_COMMAND} -E make_directory "${wdir}/tmp" "${fdir}"
      COMMAND ${FASTDDSGEN} -replace -I "${OMNI_IDL_ROOT}" -d "${wdir}" -t "${wdir}/tmp" "${rel}"
              > /dev/null
      COMMAND ${CMAKE_COMMAND} -E chdir "${wdir}" ${CMAKE_COMMAND} -E copy_if_different ${own}
              "${fdir}"
      WORKING_DIRECTORY "${OMNI_IDL_ROOT}"
      DEPENDS "${OMNI_IDL_ROOT}/${rel}" ${included}
      COMMENT "fastddsgen ${rel}"
      VERBATIM)
    list(APPEND fast_sources ${fout})
    list(APPEND fast_headers ${fhdr})

    set(cdir "${OMNI_GEN_DIR}/cyclone")
    set(cout "${cdir}/${dir}/${stem}.c")
    add_custom_command(
      OUTPUT ${cout} "${cdir}/${dir}/${stem}.h"
      COMMAND ${CMAKE_COMMAND} -E make_directory "${cdir}"
      COMMAND ${CYCLONE_IDLC} -b "${OMNI_IDL_ROOT}" -I "${OMNI_IDL_ROOT}" -o "${cdir}"
              "${OMNI_IDL_ROOT}/${rel}"
      DEPENDS "${OMNI_IDL_ROOT}/${rel}" ${included}
      COMMENT "idlc ${rel}"
      VERBATIM)
    list(APPEND cyc_sources ${cout})
  endforeach()

  set(types "${OMNI_GEN_DIR}/omni/types")
  set(glue "${OMNI_GEN_DIR}/omni/glue")
  set(idlgen_outputs
      ${plain_headers}
      "${types}/omni/msg/all.hpp" "${types}/omni/msg/type_support.hpp"
      "${types}/omni/msg/test_pattern.hpp" "${types}/omni/msg/fields.hpp"
      "${glue}/type_support.cpp" "${glue}/fastdds_convert.cpp" "${glue}/cyclone_convert.cpp"
      "${OMNI_GEN_DIR}/omni/schema/schema_hash.cpp")
  # idlgen writes into omni/{types,glue,schema}; --out names their parent.
  add_custom_command(
    OUTPUT ${idlgen_outputs}
    COMMAND Python3::Interpreter "${OMNI_IDLGEN}" --idl-root "${OMNI_IDL_ROOT}"
            --out "${OMNI_GEN_DIR}/omni" ${ARG_FILES}
    DEPENDS ${abs_files} "${OMNI_IDLGEN}"
    COMMENT "idlgen: plain types, converters, schema hash"
    VERBATIM)

  # The same schema, salted: linked in place of the real hash by the test
  # binary that plays a service built from other IDL.
  set(drift "${OMNI_GEN_DIR}/drift/schema/schema_hash.cpp")
  add_custom_command(
    OUTPUT "${drift}"
    COMMAND Python3::Interpreter "${OMNI_IDLGEN}" --idl-root "${OMNI_IDL_ROOT}"
            --out "${OMNI_GEN_DIR}/drift" --salt drift-test --schema-only ${ARG_FILES}
    DEPENDS ${abs_files} "${OMNI_IDLGEN}"
    COMMENT "idlgen: drifted schema hash for tests"
    VERBATIM)

  set(OMNI_GEN_PLAIN_HEADERS ${plain_headers} "${types}/omni/msg/all.hpp"
      "${types}/omni/msg/type_support.hpp" "${types}/omni/msg/test_pattern.hpp" PARENT_SCOPE)
  set(OMNI_GEN_TYPES_DIR "${types}" PARENT_SCOPE)
  set(OMNI_GEN_GLUE_DIR "${glue}" PARENT_SCOPE)
  set(OMNI_GEN_SCHEMA_SOURCE "${OMNI_GEN_DIR}/omni/schema/schema_hash.cpp" PARENT_SCOPE)
  set(OMNI_GEN_DRIFT_SCHEMA_SOURCE "${drift}" PARENT_SCOPE)
  set(OMNI_GEN_FASTDDS_SOURCES ${fast_sources} PARENT_SCOPE)
  set(OMNI_GEN_FASTDDS_HEADERS ${fast_headers} PARENT_SCOPE)
  set(OMNI_GEN_FASTDDS_DIR "${OMNI_GEN_DIR}/fastdds" PARENT_SCOPE)
  set(OMNI_GEN_CYCLONE_SOURCES ${cyc_sources} PARENT_SCOPE)
  set(OMNI_GEN_CYCLONE_DIR "${OMNI_GEN_DIR}/cyclone" PARENT_SCOPE)
endfunction()
