# plant_tests: the wake models and rotor grids (plant/wake), with the FLORIS reference cases
# (tests/data/floris_reference). One GoogleTest executable; every TEST is its own CTest test.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB FARM_PLANT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(plant_tests ${FARM_PLANT_TEST_SOURCES})
target_link_libraries(plant_tests PRIVATE farm_sim farm_plant farm_core nlohmann_json::nlohmann_json
                                          GTest::gtest GTest::gtest_main)
target_compile_definitions(plant_tests PRIVATE FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(plant_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
