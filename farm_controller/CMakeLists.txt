# farm_dispatch: the farm controller's blocks (demand, health schedule, dispatch and
# redistribution, PJM score and farm metrics, config loading). No bus, no I/O: only core.
file(GLOB FARM_DISPATCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dispatch/*.cpp)
list(FILTER FARM_DISPATCH_SOURCES EXCLUDE REGEX "/service/")  # the service executable: farmsim/CMakeLists.txt
add_library(farm_dispatch STATIC ${FARM_DISPATCH_SOURCES})
target_link_libraries(farm_dispatch PUBLIC farm_core)

if(FARM_BUILD_TESTS)
  # The root calls enable_testing() after its add_subdirectory() lines; a directory only writes
  # its tests into CTest when testing is enabled in it, so enable it here too (idempotent).
  enable_testing()
  add_subdirectory(tests)
endif()
