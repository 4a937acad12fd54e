# DDS Security (docs/security.md, "DDS Security"): secured runs bit-identical to plain ones on
# both vendors and mixed, unauthenticated and unauthorised participants refused, bad security
# files refused at start. Multi-process runs: they share the co-simulation runs' resource lock.
add_executable(security_tests test_dds_security.cpp)
target_link_libraries(security_tests PRIVATE farmsim_lib transport nlohmann_json::nlohmann_json
                                             GTest::gtest GTest::gtest_main)
target_include_directories(security_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support
                                                  ${CMAKE_SOURCE_DIR}/tests/multiprocess)
target_compile_definitions(security_tests PRIVATE FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                  FARMSIM_EXE="$<TARGET_FILE:farmsim>"
                                                  SERVICE_DIR="$<TARGET_FILE_DIR:farmsim>")
add_dependencies(security_tests farmsim farm_plant turbine_agent farm_controller)
gtest_discover_tests(security_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 1200 RESOURCE_LOCK farm_cosim_runs
                                LABELS "security;dds")
