# turbine_agent_control: the controller blocks. No bus, no I/O: only core.
file(GLOB_RECURSE TURBINE_AGENT_CONTROL_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/control/*.cpp)
add_library(turbine_agent_control STATIC ${TURBINE_AGENT_CONTROL_SOURCES})
target_link_libraries(turbine_agent_control PUBLIC core)

# turbine_agent_node: one agent's computation with the lock-step interface.
add_library(turbine_agent_node STATIC node/agent_node.cpp)
target_link_libraries(turbine_agent_node PUBLIC turbine_agent_control scenario transport)

# turbine_agent_service: the lock-step and real-time loops.
add_library(turbine_agent_service STATIC service/agent_service.cpp service/agent_real_time.cpp)
target_link_libraries(turbine_agent_service PUBLIC turbine_agent_node transport)

# turbine_agent: the service executable, built beside farmsim (which starts it).
add_executable(turbine_agent service/main.cpp)
set_target_properties(turbine_agent PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/farmsim)
target_link_libraries(turbine_agent PRIVATE turbine_agent_service)

# plant and plant_node: the blocks are tested in closed loop on the trimmed plant.
farm_module_tests(turbine_agent turbine_agent_control plant plant_node)
