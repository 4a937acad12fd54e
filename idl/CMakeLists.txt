# farm.idl -> the bindings of both DDS vendors, generated at build time:
#   farm_idl_fast     fastddsgen (Fast DDS 2.9): C++ classes farm::<Struct> + farm::<Struct>PubSubType,
#                     headers "fast/farm.h", "fast/farmPubSubTypes.h"
#   farm_idl_cyclone  idlc (Cyclone DDS 0.10): C structs farm_<Struct> + farm_<Struct>_desc,
#                     header "cyclone/farm.h"
# Both register the type names "farm::<Struct>", and the C and C++ symbols do not overlap, so one
# binary links both. Only transport/ links these libraries: control and physics code never sees a
# DDS header.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(FARM_IDL ${CMAKE_CURRENT_SOURCE_DIR}/farm.idl)

# The wire rules, checked before any code is generated: every struct @final (the only
# extensibility Fast DDS 2.9 and Cyclone DDS 0.10 agree on), nothing optional or unbounded.
file(READ ${FARM_IDL} _farm_idl_text)
string(REGEX REPLACE "//[^\n]*" "" _farm_idl_code "${_farm_idl_text}")
string(REGEX MATCHALL "(@[a-z_]+[ \t\n]+)*struct[ \t\n]+[A-Za-z0-9_]+" _farm_structs
             "${_farm_idl_code}")
foreach(_s IN LISTS _farm_structs)
  if(NOT _s MATCHES "@final")
    message(FATAL_ERROR "idl/farm.idl: every struct must be @final (XCDR1), found '${_s}'")
  endif()
endforeach()
foreach(_bad "@appendable" "@mutable" "@optional" "sequence<[^,>]*>" "string[ \t\n]+[a-z_]+[ \t]*;")
  if(_farm_idl_code MATCHES "${_bad}")
    message(FATAL_ERROR "idl/farm.idl: '${CMAKE_MATCH_0}' is not allowed (Fast DDS 2.9 / Cyclone "
                        "0.10 interop: @final, no @optional, bounded strings only)")
  endif()
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${FARM_IDL})

# --- Fast DDS: fastddsgen (no CMake helper in 2.9) into the build tree
set(FARM_IDL_FAST_DIR ${CMAKE_CURRENT_BINARY_DIR}/fast)
set(FARM_IDL_FAST_SOURCES ${FARM_IDL_FAST_DIR}/farm.cxx ${FARM_IDL_FAST_DIR}/farmPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${FARM_IDL_FAST_SOURCES} ${FARM_IDL_FAST_DIR}/farm.h ${FARM_IDL_FAST_DIR}/farmPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FARM_IDL_FAST_DIR}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${FARM_IDL_FAST_DIR} ${FARM_IDL}
  DEPENDS ${FARM_IDL}
  COMMENT "fastddsgen idl/farm.idl"
  VERBATIM)
add_library(farm_idl_fast STATIC ${FARM_IDL_FAST_SOURCES})
# SYSTEM: the generated headers are not ours to keep warning-free.
target_include_directories(farm_idl_fast SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(farm_idl_fast PUBLIC fastrtps fastcdr)
target_compile_options(farm_idl_fast PRIVATE -w)
set_target_properties(farm_idl_fast PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- Cyclone DDS: idlc_generate (C API) in its own folder, so its farm.h and fastddsgen's farm.h
# never shadow each other.
add_subdirectory(cyclone)
