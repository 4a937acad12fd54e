# core: shared vocabulary (config loading, performance surfaces, signals, units).
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER CORE_SOURCES EXCLUDE REGEX "/tests/")
add_library(core STATIC ${CORE_SOURCES})
target_include_directories(core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(core PUBLIC Eigen3::Eigen yaml-cpp spdlog::spdlog)
# Where `type: agc` signals find the shipped test signal when a scenario names no file.
target_compile_definitions(core PRIVATE FARM_DATA_ROOT="${CMAKE_SOURCE_DIR}")

farm_module_tests(core core)
