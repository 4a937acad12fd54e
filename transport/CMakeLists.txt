# farm_transport: the bus (bus.h) with its three adapters, in-process, Fast DDS and Cyclone DDS, in
# one library; the vendor is chosen at run time (BusOptions::vendor). The generated bindings and
# the DDS headers stay private: a consumer sees bus.h and domain_lease.h only.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(Threads REQUIRED)
find_package(spdlog REQUIRED)

add_library(farm_transport STATIC
  bus.cpp
  domain_lease.cpp
  inprocess_bus.cpp
  fast_bus.cpp
  cyclone_bus.cpp
  detail/network.cpp
  detail/queued_bus.cpp
  detail/thread_id_cache.cpp
  lockstep/participant.cpp
  lockstep/step_inbox.cpp)
target_include_directories(farm_transport PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(farm_transport
  PUBLIC farm_schema Threads::Threads spdlog::spdlog ${CMAKE_DL_LIBS}
  PRIVATE farm_idl_fast farm_idl_cyclone)

if(FARM_BUILD_TESTS)
  # The root enables testing after the components are added; enabling it here as well (it is
  # idempotent) registers transport/tests with CTest.
  enable_testing()
  add_subdirectory(tests)
endif()
