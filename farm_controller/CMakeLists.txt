# farm_controller_dispatch: the farm controller's blocks (demand, health schedule, dispatch and
# redistribution, PJM score and farm metrics, config loading). No bus, no I/O: only core.
file(GLOB FARM_CONTROLLER_DISPATCH_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/dispatch/*.cpp)
add_library(farm_controller_dispatch STATIC ${FARM_CONTROLLER_DISPATCH_SOURCES})
target_link_libraries(farm_controller_dispatch PUBLIC core)

# farm_controller_node: the farm controller's computation with the lock-step interface.
add_library(farm_controller_node STATIC node/farm_controller_node.cpp)
target_link_libraries(farm_controller_node PUBLIC farm_controller_dispatch scenario transport)

# farm_controller_service: the lock-step and real-time loops.
add_library(farm_controller_service STATIC service/farm_controller_service.cpp
                                           service/farm_controller_real_time.cpp)
target_link_libraries(farm_controller_service PUBLIC farm_controller_node transport)

# farm_controller: the service executable, built beside farmsim (which starts it).
add_executable(farm_controller service/main.cpp)
set_target_properties(farm_controller PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                 ${CMAKE_BINARY_DIR}/farmsim)
target_link_libraries(farm_controller PRIVATE farm_controller_service)

farm_module_tests(farm_controller farm_controller_dispatch farm_controller_node)
