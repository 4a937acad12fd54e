find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB FARM_CONTROLLER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(farm_controller_tests ${FARM_CONTROLLER_TEST_SOURCES})
target_link_libraries(farm_controller_tests PRIVATE farm_dispatch GTest::gtest GTest::gtest_main)
target_compile_definitions(farm_controller_tests PRIVATE FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                         FARM_BINARY_DIR="${CMAKE_BINARY_DIR}")
gtest_discover_tests(farm_controller_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
