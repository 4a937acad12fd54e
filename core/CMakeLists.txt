# farm_core: shared vocabulary (config loading, performance surfaces, signals, units).
file(GLOB_RECURSE FARM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(farm_core STATIC ${FARM_CORE_SOURCES})
target_include_directories(farm_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(farm_core PUBLIC Eigen3::Eigen yaml-cpp spdlog::spdlog)
# Where `type: agc` signals find the shipped test signal when a scenario names no file.
target_compile_definitions(farm_core PRIVATE FARM_DATA_ROOT="${CMAKE_SOURCE_DIR}")
