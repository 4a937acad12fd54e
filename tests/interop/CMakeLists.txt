# tests/interop: an independent client that proves idl/farm.idl is the whole wire contract.
#
#   farm_status_client        Fast DDS 2.9 (C++ API) subscriber of farm/TurbineStatus, built from
#                             idl/farm.idl with its own fastddsgen run: it links no project library
#                             and includes no project header (not even the farm_idl_fast target).
#   interop_status_publisher  Cyclone DDS 0.10 (C API) stand-in for a run (conductor + N agents),
#                             built from the same IDL with its own idlc run: the test peer of the
#                             client, and so a cross-vendor check of the contract.
#   compare_status.py         compares the client's CSV with a run's results folder.
#   run_interop_test.py       the CTest driver (one test per case, see its header).
#   interop_row5.yaml         the short farm scenario of the interop.farmsim_* tests, which run
#                             the client against `farmsim run --observers 1` (when farmsim exists).
#
# Works as a subdirectory of the project (add_subdirectory(interop) in tests/CMakeLists.txt) and
# as a standalone project:
#   cmake -S tests/interop -B build-interop && cmake --build build-interop -j2 &&
#   ctest --test-dir build-interop --output-on-failure
cmake_minimum_required(VERSION 3.20)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(farm_interop LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  add_compile_options(-Wall -Wextra -Wpedantic)
  enable_testing()
endif()

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_program(INTEROP_FASTDDSGEN fastddsgen REQUIRED)
find_program(INTEROP_IDLC idlc HINTS ${CycloneDDS_DIR}/../../../bin REQUIRED)
find_package(Threads REQUIRED)
# The tests and scripts use the system interpreter (standard library only).
find_program(INTEROP_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT INTEROP_PYTHON)
  find_program(INTEROP_PYTHON python3 REQUIRED)
endif()

# The contract, and nothing else from the project.
set(INTEROP_IDL ${CMAKE_CURRENT_SOURCE_DIR}/../../idl/farm.idl)
get_filename_component(INTEROP_IDL ${INTEROP_IDL} ABSOLUTE)

# --- Fast DDS binding: fastddsgen into this folder's build tree
set(_fast_dir ${CMAKE_CURRENT_BINARY_DIR}/gen_fast)
set(_fast_files ${_fast_dir}/farm.cxx ${_fast_dir}/farmPubSubTypes.cxx ${_fast_dir}/farm.h
                ${_fast_dir}/farmPubSubTypes.h)
add_custom_command(
  OUTPUT ${_fast_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_fast_dir}
  COMMAND ${INTEROP_FASTDDSGEN} -replace -d ${_fast_dir} ${INTEROP_IDL}
  DEPENDS ${INTEROP_IDL}
  COMMENT "interop: fastddsgen idl/farm.idl"
  VERBATIM)
add_library(interop_farm_fast STATIC ${_fast_dir}/farm.cxx ${_fast_dir}/farmPubSubTypes.cxx)
target_include_directories(interop_farm_fast SYSTEM PUBLIC ${_fast_dir})
target_link_libraries(interop_farm_fast PUBLIC fastrtps fastcdr)
target_compile_options(interop_farm_fast PRIVATE -w)  # generated code: not ours to keep clean

# --- Cyclone DDS binding: idlc into its own folder (its farm.h must not meet fastddsgen's)
set(_cyc_dir ${CMAKE_CURRENT_BINARY_DIR}/gen_cyclone)
add_custom_command(
  OUTPUT ${_cyc_dir}/farm.c ${_cyc_dir}/farm.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_cyc_dir}
  COMMAND ${INTEROP_IDLC} -x final -Wno-implicit-extensibility -o ${_cyc_dir} ${INTEROP_IDL}
  DEPENDS ${INTEROP_IDL}
  COMMENT "interop: idlc idl/farm.idl"
  VERBATIM)
add_library(interop_farm_cyclone STATIC ${_cyc_dir}/farm.c)
target_include_directories(interop_farm_cyclone SYSTEM PUBLIC ${_cyc_dir})
target_link_libraries(interop_farm_cyclone PUBLIC CycloneDDS::ddsc)
target_compile_options(interop_farm_cyclone PRIVATE -w)

add_executable(farm_status_client farm_status_client.cpp)
target_link_libraries(farm_status_client PRIVATE interop_farm_fast Threads::Threads)

add_executable(interop_status_publisher interop_status_publisher.cpp)
target_link_libraries(interop_status_publisher PRIVATE interop_farm_cyclone)

# --- tests: one per case; each leases its own DDS domain (170..232, flock, as
# transport/domain_lease.h does), so they run in parallel with each other and with the project's
# DDS tests.
set(INTEROP_CASES roundtrip missing_step duplicate out_of_order non_finite unknown_turbine
                  stop_failed timeout sigterm)
foreach(_case IN LISTS INTEROP_CASES)
  add_test(
    NAME interop.${_case}
    COMMAND
      ${INTEROP_PYTHON} -B ${CMAKE_CURRENT_SOURCE_DIR}/run_interop_test.py --case ${_case}
      --client $<TARGET_FILE:farm_status_client> --publisher
      $<TARGET_FILE:interop_status_publisher> --compare
      ${CMAKE_CURRENT_SOURCE_DIR}/compare_status.py --work-dir
      ${CMAKE_CURRENT_BINARY_DIR}/test_${_case})
  set_tests_properties(interop.${_case} PROPERTIES TIMEOUT 180 LABELS "interop;dds")
endforeach()

# --- the client against a real multi-process run (farmsim run --observers 1), one test per
# vendor setup, and two secured (farmsim_secure: with observer certificates;
# farmsim_secure_uncertified: without, it reads nothing): in the project build with its farmsim target, standalone with
# -DINTEROP_FARMSIM=/path/to/farmsim.
set(INTEROP_FARMSIM "" CACHE FILEPATH "farmsim executable for the interop.farmsim_* tests")
if(TARGET farmsim)
  set(_farmsim $<TARGET_FILE:farmsim>)
elseif(INTEROP_FARMSIM)
  set(_farmsim ${INTEROP_FARMSIM})
endif()
if(DEFINED _farmsim)
  foreach(_vendor cyclone fast mixed secure secure_uncertified)
    add_test(
      NAME interop.farmsim_${_vendor}
      COMMAND
        ${INTEROP_PYTHON} -B ${CMAKE_CURRENT_SOURCE_DIR}/run_interop_test.py --case
        farmsim_${_vendor} --client $<TARGET_FILE:farm_status_client> --publisher
        $<TARGET_FILE:interop_status_publisher> --compare ${CMAKE_CURRENT_SOURCE_DIR}/compare_status.py
        --farmsim ${_farmsim} --scenario ${CMAKE_CURRENT_SOURCE_DIR}/interop_row5.yaml --work-dir
        ${CMAKE_CURRENT_BINARY_DIR}/test_farmsim_${_vendor})
    set_tests_properties(interop.farmsim_${_vendor} PROPERTIES TIMEOUT 360 LABELS "interop;dds")
  endforeach()
endif()
