# A foreign participant on a run's domain (forged references, commands, records, Stop) and the
# loopback exposure of the services: multi-process, over DDS, label "security".
add_executable(security_tests test_foreign_writers.cpp)
target_link_libraries(security_tests PRIVATE transport nlohmann_json::nlohmann_json GTest::gtest
                                             GTest::gtest_main)
target_include_directories(security_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support
                                                  ${CMAKE_SOURCE_DIR}/tests/multiprocess)
target_compile_definitions(security_tests PRIVATE FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                  FARMSIM_EXE="$<TARGET_FILE:farmsim>")
add_dependencies(security_tests farmsim farm_plant turbine_agent farm_controller)
gtest_discover_tests(security_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 900 RESOURCE_LOCK farm_cosim_runs LABELS "security;dds")
