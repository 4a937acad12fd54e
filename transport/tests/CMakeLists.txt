# transport_tests: the bus in-process and over both DDS vendors, every vendor pair in one process
# (basics, delivery, per-turbine partitions).
# Each test runs in its own process (gtest_discover_tests) on its own DDS domain id, reserved with
# DomainLease from kTestDomainFirst..kTestDomainLast, so tests run in parallel, with each other
# and with other runs on the host, without seeing each other.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(transport_tests
  test_bus_basics.cpp
  test_bus_delivery.cpp
  test_bus_discovery.cpp
  test_bus_partitions.cpp
  test_participant_lease.cpp
  test_receive_path_writes.cpp
  test_thread_id_cache.cpp)
# fastrtps: test_participant_lease.cpp reads the announced leases with a bare Fast DDS participant.
find_package(fastrtps REQUIRED)
target_link_libraries(transport_tests PRIVATE farm_transport fastrtps GTest::gtest
                                              GTest::gtest_main)
gtest_discover_tests(transport_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS transport)
