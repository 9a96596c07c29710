# The IDL files one file includes, directly or through others, as absolute paths under its
# include root. A generator's output inlines the types it includes (idlc copies their layout
# into each .c, fastddsgen their plainness into each PubSubTypes.h), so a run depends on them
# as on its own file; and an edit to the file may change what it includes, so it re-runs the
# configuration that computed this.
function(omni_idl_includes root rel out_var)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${root}/${rel}")
  set(seen "")
  set(pending "${rel}")
  while(pending)
    list(POP_FRONT pending current)
    file(STRINGS "${root}/${current}" lines REGEX "^#include \"[^\"]+\"")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" included "${line}")
      if(NOT included IN_LIST seen)
        list(APPEND seen "${included}")
        list(APPEND pending "${included}")
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${root}/${included}")
      endif()
    endforeach()
  endwhile()
  list(TRANSFORM seen PREPEND "${root}/")
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()
