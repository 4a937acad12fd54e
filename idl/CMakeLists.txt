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

# The C++ side of the schema, generated from the IDL by generate.py (standard-library Python, the
# system interpreter), which also enforces the wire rules (every struct @final, nothing optional,
# unbounded or a sequence) and fails with file:line on anything it does not understand:
#   farm_schema       plain structs, Topic, TopicOf<T>, Messages, Schema<T>::fields:
#                     "idl/farm_messages.h" (standard library only: any target may include it)
#   fast/farm_wire.h, cyclone/farm_wire.h: to_wire()/from_wire() and Wire<T> for each vendor, seen
#                     through farm_idl_fast and farm_idl_cyclone
find_program(FARM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FARM_PYTHON)
  find_program(FARM_PYTHON python3 REQUIRED)
endif()
set(FARM_IDL_GENERATOR ${CMAKE_CURRENT_SOURCE_DIR}/generate.py)
set(FARM_SCHEMA_DIR ${CMAKE_CURRENT_BINARY_DIR}/schema)
set(FARM_SCHEMA_HEADERS ${FARM_SCHEMA_DIR}/idl/farm_messages.h
                        ${CMAKE_CURRENT_BINARY_DIR}/fast/farm_wire.h
                        ${CMAKE_CURRENT_BINARY_DIR}/cyclone/farm_wire.h)
add_custom_command(
  OUTPUT ${FARM_SCHEMA_HEADERS}
  COMMAND ${FARM_PYTHON} ${FARM_IDL_GENERATOR} ${FARM_IDL}
          --plain ${FARM_SCHEMA_DIR}/idl/farm_messages.h
          --fast ${CMAKE_CURRENT_BINARY_DIR}/fast/farm_wire.h
          --cyclone ${CMAKE_CURRENT_BINARY_DIR}/cyclone/farm_wire.h
  DEPENDS ${FARM_IDL} ${FARM_IDL_GENERATOR}
  COMMENT "generate.py idl/farm.idl"
  VERBATIM)
add_custom_target(farm_schema_generate DEPENDS ${FARM_SCHEMA_HEADERS})
add_library(farm_schema INTERFACE)
target_include_directories(farm_schema INTERFACE ${FARM_SCHEMA_DIR})
add_dependencies(farm_schema farm_schema_generate)

# --- Fast DDS: fastddsgen (no CMake helper in 2.9) into the build tree
set(FARM_IDL_FAST_DIR ${CMAKE_CURRENT_BINARY_DIR}/fast)
set(FARM_IDL_FAST_SOURCES ${FARM_IDL_FAST_DIR}/farm.cxx ${FARM_IDL_FAST_DIR}/farmPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${FARM_IDL_FAST_SOURCES} ${FARM_IDL_FAST_DIR}/farm.h ${FARM_IDL_FAST_DIR}/farmPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FARM_IDL_FAST_DIR}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${FARM_IDL_FAST_DIR} ${FARM_IDL}
  # After generate.py: an IDL that breaks the wire rules fails there, with its line.
  DEPENDS ${FARM_IDL} ${FARM_SCHEMA_DIR}/idl/farm_messages.h
  COMMENT "fastddsgen idl/farm.idl"
  VERBATIM)
add_library(farm_idl_fast STATIC ${FARM_IDL_FAST_SOURCES})
# SYSTEM: the generated headers are not ours to keep warning-free.
target_include_directories(farm_idl_fast SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(farm_idl_fast PUBLIC farm_schema fastrtps fastcdr)
target_compile_options(farm_idl_fast PRIVATE -w)
set_target_properties(farm_idl_fast PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- Cyclone DDS: idlc_generate (C API) in its own folder, so its farm.h and fastddsgen's farm.h
# never shadow each other.
add_subdirectory(cyclone)
