# The layering of docs/architecture.md, checked on the sources' #include lines:
#   1. no file of a role or shared library (core, scenario, plant, turbine_agent,
#      farm_controller, recorder) includes farmsim/: the command line depends on the roles,
#      never the other way;
#   2. control and physics code (core, plant outside node/ and service/, turbine_agent/control,
#      farm_controller/dispatch) includes no DDS header (fastdds/, fastrtps/, fastcdr/, dds/,
#      the generated bindings fast/ and cyclone/) and nothing of transport/: it stays testable
#      and reusable without a bus.
# Usage: cmake -DSOURCE_DIR=<tree> -P check_layering.cmake (fails listing every offending line).
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "check_layering.cmake: pass -DSOURCE_DIR=<source tree>")
endif()

set(_violations "")

function(_farm_scan folders forbidden_regex why)
  set(_globs "")
  foreach(folder IN LISTS folders)
    list(APPEND _globs ${SOURCE_DIR}/${folder}/*.h ${SOURCE_DIR}/${folder}/*.cpp)
  endforeach()
  file(GLOB_RECURSE _files RELATIVE ${SOURCE_DIR} ${_globs})
  set(_found "${_violations}")
  foreach(f IN LISTS _files)
    # plant/node and plant/service are the plant's bus side: rule 2 does not apply to them.
    if(ARGN AND f MATCHES "${ARGN}")
      continue()
    endif()
    file(STRINGS ${SOURCE_DIR}/${f} _lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
    foreach(line IN LISTS _lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]*)[>\"].*" "\\1" _path "${line}")
      if(_path MATCHES "${forbidden_regex}")
        list(APPEND _found "${f}: #include ${_path} (${why})")
      endif()
    endforeach()
  endforeach()
  set(_violations "${_found}" PARENT_SCOPE)
endfunction()

_farm_scan("core;scenario;plant;turbine_agent;farm_controller;recorder" "^farmsim/"
           "a role includes the command line")
_farm_scan("core;plant;turbine_agent/control;farm_controller/dispatch"
           "^(fastdds|fastrtps|fastcdr|dds|fast|cyclone|transport)/"
           "control or physics code includes a DDS header" "^plant/(node|service)/")

if(_violations)
  list(LENGTH _violations _n)
  string(REPLACE ";" "\n  " _list "${_violations}")
  message(FATAL_ERROR "${_n} include(s) against docs/architecture.md:\n  ${_list}")
endif()
message(STATUS "layering: no role includes farmsim/, no control or physics code a DDS header")
