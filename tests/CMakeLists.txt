# The cross-module suites. A block's own tests live beside it, in <module>/tests/ (the root's
# farm_module_tests); tests/closed_loop holds the controller's tests on the plant it controls.
# One GoogleTest executable per folder; every TEST is its own CTest test.
function(farm_test_folder name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             FARM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

farm_test_folder(closed_loop_tests closed_loop farmsim_lib)
farm_test_folder(cli_tests cli core)
if(TARGET cli_tests)
  add_dependencies(cli_tests farmsim)
  target_compile_definitions(cli_tests PRIVATE FARMSIM_EXE="$<TARGET_FILE:farmsim>")
endif()
add_subdirectory(interop)

# Multi-process runs over DDS: farmsim and the services as child processes. The runs hold one
# resource lock so that at most one of these tests loads the 2 cores at a time.
file(GLOB _mp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/multiprocess/*.cpp)
add_executable(multiprocess_tests ${_mp_sources})
# farmsim_lib: one test calls launch_and_record itself, with a progress callback that throws.
target_link_libraries(multiprocess_tests PRIVATE farmsim_lib transport
                                                 nlohmann_json::nlohmann_json GTest::gtest
                                                 GTest::gtest_main)
target_include_directories(multiprocess_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(multiprocess_tests PRIVATE FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                      FARMSIM_EXE="$<TARGET_FILE:farmsim>")
add_dependencies(multiprocess_tests farmsim)
gtest_discover_tests(multiprocess_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 1200 RESOURCE_LOCK farm_cosim_runs)
# Real-time mode's fault model: agent, farm controller and plant killed mid-run.
add_executable(fault_tests faults/test_real_time_faults.cpp)
target_link_libraries(fault_tests PRIVATE transport nlohmann_json::nlohmann_json GTest::gtest
                                          GTest::gtest_main)
target_include_directories(fault_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
                                               ${CMAKE_CURRENT_SOURCE_DIR}/multiprocess)
target_compile_definitions(fault_tests PRIVATE FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                               FARMSIM_EXE="$<TARGET_FILE:farmsim>")
add_dependencies(fault_tests farmsim farm_plant turbine_agent farm_controller)
gtest_discover_tests(fault_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 RESOURCE_LOCK farm_cosim_runs LABELS "faults;dds")
add_subdirectory(multihost)
add_subdirectory(security)

# The benchmark's plot (scripts/plot_cosim_scaling.py) on a small JSON file, and its errors.
# Debian's python3 first (it has matplotlib, from scripts/setup), as tests/multihost does.
find_program(BENCH_PLOT_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BENCH_PLOT_PYTHON)
  find_program(BENCH_PLOT_PYTHON python3 REQUIRED)
endif()
add_test(NAME bench.plot_cosim_scaling
         COMMAND ${BENCH_PLOT_PYTHON} -B ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_plot_cosim_scaling.py
                 ${CMAKE_SOURCE_DIR}/scripts/plot_cosim_scaling.py)
set_tests_properties(bench.plot_cosim_scaling PROPERTIES TIMEOUT 300 LABELS "bench")

# The code is clang-formatted (.clang-format at the root): every C++ file of the project's folders,
# with Debian 12's clang-format 14 (another major version formats some constructs differently).
find_program(FARM_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(FARM_CLANG_FORMAT)
  execute_process(COMMAND ${FARM_CLANG_FORMAT} --version OUTPUT_VARIABLE _farm_clang_format_version)
endif()
if(FARM_CLANG_FORMAT AND _farm_clang_format_version MATCHES "version 14\\.")
  set(_farm_cxx_globs)
  foreach(folder core plant turbine_agent farm_controller scenario recorder transport farmsim bench
                 tests)
    list(APPEND _farm_cxx_globs ${CMAKE_SOURCE_DIR}/${folder}/*.cpp ${CMAKE_SOURCE_DIR}/${folder}/*.h)
  endforeach()
  file(GLOB_RECURSE _farm_cxx CONFIGURE_DEPENDS ${_farm_cxx_globs})
  add_test(NAME style.clang_format COMMAND ${FARM_CLANG_FORMAT} --dry-run --Werror ${_farm_cxx})
  set_tests_properties(style.clang_format PROPERTIES TIMEOUT 300 LABELS "style")
else()
  message(STATUS "clang-format 14 not found: the style.clang_format test is left out "
                 "(scripts/setup installs it)")
endif()

# Every service and farmsim (which holds the recorder) export syscall(), the thread-id cache of
# transport/detail/thread_id_cache.h: without the export Fast DDS's calls go to libc's, and every
# sample received costs eight system calls more, with nothing else to show it.
foreach(_target farm_plant turbine_agent farm_controller farmsim)
  add_test(NAME transport.exports_syscall.${_target}
           COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:${_target}> -DSYMBOL=syscall
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exported_symbol.cmake)
  set_tests_properties(transport.exports_syscall.${_target} PROPERTIES TIMEOUT 60 LABELS "transport")
endforeach()

# The layering of docs/architecture.md on the sources' includes, and the check itself: on a tree
# with one offending include of each kind it must fail.
add_test(NAME architecture.layering
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layering.cmake)
foreach(_case farmsim_include dds_include)
  add_test(NAME architecture.layering_rejects_${_case}
           COMMAND ${CMAKE_COMMAND}
                   -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/architecture/violations/${_case}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layering.cmake)
  set_tests_properties(architecture.layering_rejects_${_case} PROPERTIES WILL_FAIL TRUE)
endforeach()
set_tests_properties(architecture.layering architecture.layering_rejects_farmsim_include
                     architecture.layering_rejects_dds_include
                     PROPERTIES TIMEOUT 60 LABELS "architecture")
