# farm_sim: in-process simulation runner, results writer, studies. farmsim: the command line.
file(GLOB FARM_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp)
add_library(farm_sim STATIC ${FARM_SIM_SOURCES})
target_link_libraries(farm_sim PUBLIC farm_dispatch farm_plant farm_control farm_core nlohmann_json::nlohmann_json
                                      PkgConfig::XXHASH)
target_compile_definitions(farm_sim PRIVATE FARM_VERSION="${FARM_VERSION}" FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(farmsim main.cpp)
target_link_libraries(farmsim PRIVATE farm_sim CLI11::CLI11)
