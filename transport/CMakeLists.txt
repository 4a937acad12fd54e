# transport: the bus (bus.h) with its three adapters, in-process, Fast DDS and Cyclone DDS, in
# one library; the vendor is chosen at run time (BusOptions::vendor). The generated bindings and
# the DDS headers stay private: a consumer sees bus.h and domain_lease.h only.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(Threads REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED)
# Cyclone's DDS Security plugins (Debian: a private folder of libddsc's package).
find_library(FARM_CYCLONE_SECURITY_AUTH dds_security_auth
  PATHS ${CMAKE_LIBRARY_ARCHITECTURE} PATH_SUFFIXES libddsc0debian ${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian
  REQUIRED)
get_filename_component(FARM_CYCLONE_SECURITY_DIR ${FARM_CYCLONE_SECURITY_AUTH} DIRECTORY)

add_library(transport STATIC
  bus.cpp
  domain_lease.cpp
  inprocess_bus.cpp
  fast_bus.cpp
  cyclone_bus.cpp
  detail/loopback_bind.cpp
  detail/network.cpp
  detail/queued_bus.cpp
  detail/thread_id_cache.cpp
  security/identity.cpp
  security/security_options.cpp
  security/vendor_security.cpp
  lockstep/participant.cpp
  lockstep/plant_records.cpp
  lockstep/roster.cpp
  lockstep/status_records.cpp
  lockstep/step_inbox.cpp
  service/loop_support.cpp
  service/service_runtime.cpp)
target_include_directories(transport PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(transport
  PUBLIC farm_schema Threads::Threads spdlog::spdlog CLI11::CLI11 core ${CMAKE_DL_LIBS}
  PRIVATE farm_idl_fast farm_idl_cyclone OpenSSL::Crypto)
target_compile_definitions(transport PRIVATE
  FARM_CYCLONE_SECURITY_DIR="${FARM_CYCLONE_SECURITY_DIR}")

if(FARM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
