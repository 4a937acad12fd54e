# farm_control: the controller blocks. No bus, no I/O: only core.
file(GLOB_RECURSE FARM_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/control/*.cpp)
list(FILTER FARM_CONTROL_SOURCES EXCLUDE REGEX "/service/")  # the service executable: farmsim/CMakeLists.txt
add_library(farm_control STATIC ${FARM_CONTROL_SOURCES})
target_link_libraries(farm_control PUBLIC farm_core)
