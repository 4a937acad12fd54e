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

# The schema generated from idl/farm.idl (idl/generate.py): every field of every message survives
# both vendors' conversions (schema.round_trip), and a field added to a scratch copy of the IDL
# reaches the plain structs, the field list and both vendors with no other edit
# (schema.new_field_reaches_every_layer: runs both DDS generators and a compiler, about a minute).
add_executable(schema_roundtrip schema_roundtrip.cpp)
target_link_libraries(schema_roundtrip PRIVATE farm_idl_fast farm_idl_cyclone)
add_test(NAME schema.round_trip COMMAND schema_roundtrip)
find_program(FARM_IDLC idlc HINTS ${CycloneDDS_DIR}/../../../bin REQUIRED)
add_test(NAME schema.new_field_reaches_every_layer
         COMMAND ${FARM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/schema_new_field_test.py
                 --source-dir ${CMAKE_SOURCE_DIR} --work-dir ${CMAKE_CURRENT_BINARY_DIR}/schema_scratch
                 --cxx ${CMAKE_CXX_COMPILER} --cc ${CMAKE_C_COMPILER}
                 --fastddsgen ${FASTDDSGEN_EXECUTABLE} --idlc ${FARM_IDLC})
set_tests_properties(schema.round_trip schema.new_field_reaches_every_layer
                     PROPERTIES LABELS "transport;schema")
set_tests_properties(schema.new_field_reaches_every_layer PROPERTIES TIMEOUT 600)
