# Who may join and write (docs/security.md), multi-process over DDS, label "security":
# - a foreign participant on a run's domain (forged references, commands, records, Stop) and the
#   loopback exposure of the services;
# - DDS Security: secured runs bit-identical to plain ones, unauthenticated and unauthorised
#   participants refused, bad security files refused at start.
# The runs share the co-simulation runs' resource lock.
add_executable(security_tests test_foreign_writers.cpp test_dds_security.cpp)
find_package(OpenSSL REQUIRED)  # the identity certificates' GUID order
target_link_libraries(security_tests PRIVATE farmsim_lib transport OpenSSL::Crypto
                                             nlohmann_json::nlohmann_json GTest::gtest
                                             GTest::gtest_main)
target_include_directories(security_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support
                                                  ${CMAKE_SOURCE_DIR}/tests/multiprocess)
target_compile_definitions(security_tests PRIVATE FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                  FARMSIM_EXE="$<TARGET_FILE:farmsim>"
                                                  SERVICE_DIR="$<TARGET_FILE_DIR:farmsim>")
add_dependencies(security_tests farmsim farm_plant turbine_agent farm_controller)
gtest_discover_tests(security_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 1200 RESOURCE_LOCK farm_cosim_runs LABELS "security;dds")

# Every service and farmsim export bind(), the loopback rebinding of
# transport/detail/loopback_bind.h: without the export Cyclone DDS's receive sockets of a loopback
# run listen on 0.0.0.0 (the Cyclone adapter then refuses to make a loopback bus).
foreach(_target farm_plant turbine_agent farm_controller farmsim)
  add_test(NAME security.exports_bind.${_target}
           COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:${_target}> -DSYMBOL=bind
                   -P ${CMAKE_SOURCE_DIR}/tests/check_exported_symbol.cmake)
  set_tests_properties(security.exports_bind.${_target} PROPERTIES TIMEOUT 60 LABELS "security")
endforeach()
