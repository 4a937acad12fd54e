# farmsim_lib: the in-process runner, the launcher, results writing, studies, deploy generators.
# farmsim: the command line, one file per subcommand in commands/.
file(GLOB FARMSIM_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/lib/cosim/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/lib/deploy/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/lib/security/*.cpp)
add_library(farmsim_lib STATIC ${FARMSIM_LIB_SOURCES})
target_link_libraries(farmsim_lib PUBLIC recorder plant_node turbine_agent_node farm_controller_node
                                         scenario transport CLI11::CLI11 spdlog::spdlog
                                         nlohmann_json::nlohmann_json PkgConfig::XXHASH)
target_compile_definitions(farmsim_lib PRIVATE FARM_VERSION="${FARM_VERSION}"
                                               FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

file(GLOB FARMSIM_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(farmsim main.cpp ${FARMSIM_COMMAND_SOURCES})
target_link_libraries(farmsim PRIVATE farmsim_lib CLI11::CLI11)
# farmsim run starts the services from beside itself.
add_dependencies(farmsim farm_plant turbine_agent farm_controller)

farm_module_tests(farmsim farmsim_lib)
