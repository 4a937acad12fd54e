# plant: turbine dynamics, inflow and turbulence, wakes, the integrator and the trim. No bus.
file(GLOB_RECURSE PLANT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER PLANT_SOURCES EXCLUDE REGEX "/(node|service|tests)/")
add_library(plant STATIC ${PLANT_SOURCES})
target_link_libraries(plant PUBLIC core SUNDIALS::cvode_shared SUNDIALS::kinsol_shared
                                   SUNDIALS::nvecserial_shared
                                   SUNDIALS::sunlinsolband_shared SUNDIALS::sunmatrixband_shared PkgConfig::FFTW3)

# plant_node: the plant's side of a farm run with the lock-step interface, and the closed-loop
# trim it starts from (the turbines' controllers, for the trim only).
file(GLOB PLANT_NODE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/node/*.cpp)
add_library(plant_node STATIC ${PLANT_NODE_SOURCES})
target_link_libraries(plant_node PUBLIC plant turbine_agent_control scenario transport)

# plant_service: the lock-step and real-time loops; a lost agent's turbine runs the agent's node
# inside the plant (its local controller).
add_library(plant_service STATIC service/plant_service.cpp service/plant_real_time.cpp)
target_link_libraries(plant_service PUBLIC plant_node turbine_agent_node transport)

# farm_plant: the service executable, built beside farmsim (which starts it).
add_executable(farm_plant service/main.cpp)
set_target_properties(farm_plant PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/farmsim)
target_link_libraries(farm_plant PRIVATE plant_service)

farm_module_tests(plant plant plant_node)
