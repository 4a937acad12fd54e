# farm_sim: in-process simulation runner, results writer, studies. farmsim: the command line.
file(GLOB FARM_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/lib/nodes/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/lib/deploy/*.cpp)
add_library(farm_sim STATIC ${FARM_SIM_SOURCES})
target_link_libraries(farm_sim PUBLIC farm_dispatch farm_plant farm_control farm_core farm_transport nlohmann_json::nlohmann_json
                                      PkgConfig::XXHASH)
target_compile_definitions(farm_sim PRIVATE FARM_VERSION="${FARM_VERSION}" FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(farmsim main.cpp)
target_link_libraries(farmsim PRIVATE farm_cosim farm_sim CLI11::CLI11)

# The co-simulation: the participants' lock-step loops, the recorder and the launcher (farm_cosim),
# and the service executables, one per role, built next to farmsim (which starts them).
file(GLOB FARM_COSIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/cosim/*.cpp)
add_library(farm_cosim STATIC ${FARM_COSIM_SOURCES})
target_link_libraries(farm_cosim PUBLIC farm_sim farm_transport CLI11::CLI11 spdlog::spdlog)
foreach(_service farm_plant:plant turbine_agent:turbine_agent farm_controller:farm_controller)
  string(REPLACE ":" ";" _pair ${_service})
  list(GET _pair 0 _exe)
  list(GET _pair 1 _dir)
  add_executable(${_exe}_service ${CMAKE_SOURCE_DIR}/${_dir}/service/main.cpp)
  set_target_properties(${_exe}_service PROPERTIES OUTPUT_NAME ${_exe}
                                                   RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  target_link_libraries(${_exe}_service PRIVATE farm_cosim)
  add_dependencies(farmsim ${_exe}_service)
endforeach()
