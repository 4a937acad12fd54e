# Cyclone DDS binding of idl/farm.idl (see ../CMakeLists.txt): idlc writes farm.c and farm.h into
# this folder's build directory; farm_idl_cyclone compiles farm.c once (idlc_generate's own
# INTERFACE target would compile it into every consumer).
idlc_generate(TARGET farm_idl_cyclone_gen FILES ${FARM_IDL}
              DEFAULT_EXTENSIBILITY final WARNINGS no-implicit-extensibility)
add_library(farm_idl_cyclone STATIC ${CMAKE_CURRENT_BINARY_DIR}/farm.c)
# The generated rule is shared with farm_idl_cyclone_gen_generate: order them so it runs once.
add_dependencies(farm_idl_cyclone farm_idl_cyclone_gen_generate farm_schema_generate)
target_include_directories(farm_idl_cyclone SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/..)
target_link_libraries(farm_idl_cyclone PUBLIC farm_schema CycloneDDS::ddsc)
target_compile_options(farm_idl_cyclone PRIVATE -w)
set_target_properties(farm_idl_cyclone PROPERTIES POSITION_INDEPENDENT_CODE ON)
