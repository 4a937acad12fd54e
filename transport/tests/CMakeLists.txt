# transport_tests: the bus in-process and over both DDS vendors, every vendor pair in one process
# (basics, delivery, per-turbine partitions).
# Each test runs in its own process (gtest_discover_tests) on its own DDS domain id, reserved with
# DomainLease from kTestDomainFirst..kTestDomainLast, so tests run in parallel, with each other
# and with other runs on the host, without seeing each other.
file(GLOB TRANSPORT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(transport_tests ${TRANSPORT_TEST_SOURCES})
# fastrtps: test_participant_lease.cpp reads the announced leases with a bare Fast DDS participant.
find_package(fastrtps REQUIRED)
target_link_libraries(transport_tests PRIVATE transport fastrtps GTest::gtest GTest::gmock
                                              GTest::gtest_main)
gtest_discover_tests(transport_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS transport)
