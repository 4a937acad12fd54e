# libFuzzer targets (-DFARM_FUZZ=ON, clang; the root adds -fsanitize=fuzzer-no-link to every
# library, scripts/ci-fuzz adds -DFARM_SANITIZE=address,undefined). One fuzz_<target>.cpp each;
# its seed corpus is corpus/<target>/. Run one: build/fuzz/fuzz_<target> fuzz/corpus/<target>.
#   fuzz_scenario           farm and single-turbine scenario YAML (configs/scenarios/)
#   fuzz_turbine            turbine YAML (configs/turbines/)
#   fuzz_controller         turbine controller YAML (configs/controllers/)
#   fuzz_farm               the project's farm YAML (configs/farms/)
#   fuzz_floris             FLORIS v4 input YAML, read by the same farm loader
#   fuzz_performance_table  performance-table CSV
#   fuzz_signal_csv         signal CSV (read_csv_series)
#   fuzz_bus_sample         a received sample: each vendor's deserializer, then the inbox checks
set(FARM_FUZZ_TARGETS scenario turbine controller farm floris performance_table signal_csv
                      bus_sample)

function(farm_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

farm_fuzz_target(turbine)
target_link_libraries(fuzz_turbine PRIVATE core)
farm_fuzz_target(farm)
target_link_libraries(fuzz_farm PRIVATE core)
farm_fuzz_target(floris)
target_link_libraries(fuzz_floris PRIVATE core)
farm_fuzz_target(performance_table)
target_link_libraries(fuzz_performance_table PRIVATE core)
farm_fuzz_target(signal_csv)
target_link_libraries(fuzz_signal_csv PRIVATE core)
farm_fuzz_target(controller)
target_link_libraries(fuzz_controller PRIVATE turbine_agent_control)
# The single-turbine loader is farmsim_lib's scenario.cpp alone (not the whole library): it needs
# only the plant's wind factory.
farm_fuzz_target(scenario ${CMAKE_SOURCE_DIR}/farmsim/lib/scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE scenario plant)
# The generated bindings are private to transport; this target is their other reader.
farm_fuzz_target(bus_sample bus_sample_fast.cpp bus_sample_cyclone.cpp)
target_link_libraries(fuzz_bus_sample PRIVATE transport farm_idl_fast farm_idl_cyclone)

add_custom_target(fuzz_targets)
foreach(_t ${FARM_FUZZ_TARGETS})
  add_dependencies(fuzz_targets fuzz_${_t})
endforeach()
