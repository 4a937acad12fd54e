find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable per folder; every TEST is its own CTest test.
function(farm_test_folder name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             FARM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

farm_test_folder(unit_tests unit farm_sim farm_plant farm_control farm_core)
farm_test_folder(closed_loop_tests closed_loop farm_sim farm_plant farm_control farm_core)
farm_test_folder(cli_tests cli farm_core)
if(TARGET cli_tests)
  add_dependencies(cli_tests farmsim)
  target_compile_definitions(cli_tests PRIVATE FARMSIM_EXE="$<TARGET_FILE:farmsim>")
endif()
