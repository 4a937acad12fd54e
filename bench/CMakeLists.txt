find_package(benchmark REQUIRED)
file(GLOB FARM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(FARM_BENCH_SOURCES)
  add_executable(farm_bench ${FARM_BENCH_SOURCES})
  target_link_libraries(farm_bench PRIVATE farmsim_lib benchmark::benchmark)
  target_compile_definitions(farm_bench PRIVATE FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# cosim_scaling: the lock-step co-simulation for 1..100 turbines in-process and over each DDS
# vendor, with a bare ping-pong per vendor (bench/README.md). It starts the service executables
# built beside farmsim, so it depends on them; farm_bench depends on it, so that building the
# benchmarks builds both.
add_executable(cosim_scaling cosim/cosim_scaling.cpp)
target_link_libraries(cosim_scaling PRIVATE farmsim_lib plant_service turbine_agent_service
                                            farm_controller_service recorder transport CLI11::CLI11
                                            nlohmann_json::nlohmann_json spdlog::spdlog)
target_compile_definitions(cosim_scaling PRIVATE
  FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FARM_SERVICE_DIR_DEFAULT="$<TARGET_FILE_DIR:farm_plant>")
add_dependencies(cosim_scaling farm_plant turbine_agent farm_controller)
if(TARGET farm_bench)
  add_dependencies(farm_bench cosim_scaling)
endif()

# udp_star: the floor of a lock-step step with one process per turbine, without DDS (one UDP
# datagram to each of N processes and one back per round; bench/README.md).
add_executable(udp_star cosim/udp_star.cpp)
target_link_libraries(udp_star PRIVATE CLI11::CLI11)
if(TARGET farm_bench)
  add_dependencies(farm_bench udp_star)
endif()
