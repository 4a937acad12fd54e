# tests/containers: the image and the generated deployments in real containers (rootful podman),
# in tests/CMakeLists.txt with add_subdirectory(containers). Driver: containers_test.py.
#
#   containers.base_image   deploy/base-image: Debian 12 from Debian packages (kept if present)
#   containers.image        deploy/build-image --binaries $<TARGET_FILE_DIR:farmsim>: the
#                           runtime image from this build's executables (no compile in the
#                           image), once per run; FARM_CONTAINERS_FULL_BUILD=1 in the environment
#                           builds the full Dockerfile instead (toolchain and compile in the
#                           build stage, 7-10 min on 2 cores). Then user, entrypoint, contents,
#                           health check, in-process run = the host's output_hash
#   containers.farm_<dds>   `farmsim deploy compose` of a 3-turbine farm by podman-compose: six
#                           containers; output_hash = the in-process run's (cyclone, fast, mixed)
#   containers.farm_mixed_secure  the same with mixed vendors and --secure: one secret per
#                           participant, each service mounting only its own; output_hash = the
#                           in-process run's
#   containers.kill_<role>  real time: the agent's / farm controller's container killed at 20 s,
#                           started again; safe mode and hand-back, every sample recorded
#   containers.kube_play    `farmsim deploy k8s --pods` through `podman kube play`
#
# The image test is the fixture the others require (FIXTURES_SETUP/REQUIRED), so the image is
# built once per CTest run. Skipped (exit 77, with the reason) without podman or root.
find_program(CONTAINERS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT CONTAINERS_PYTHON)
  find_program(CONTAINERS_PYTHON python3 REQUIRED)
endif()
set(_driver ${CONTAINERS_PYTHON} -B ${CMAKE_CURRENT_SOURCE_DIR}/containers_test.py)
set(_common --source-dir ${CMAKE_SOURCE_DIR} --farmsim $<TARGET_FILE:farmsim>)

add_test(NAME containers.base_image COMMAND ${_driver} base-image ${_common} --work-dir
                                            ${CMAKE_CURRENT_BINARY_DIR}/base_image)
set_tests_properties(containers.base_image PROPERTIES FIXTURES_SETUP containers_base TIMEOUT 1800)

add_test(NAME containers.image COMMAND ${_driver} image ${_common} --binaries
                                       $<TARGET_FILE_DIR:farmsim> --work-dir
                                       ${CMAKE_CURRENT_BINARY_DIR}/image)
set_tests_properties(
  containers.image PROPERTIES FIXTURES_REQUIRED containers_base FIXTURES_SETUP containers_image
                              TIMEOUT 3600 RESOURCE_LOCK farm_cosim_runs)

foreach(_dds cyclone fast mixed)
  add_test(NAME containers.farm_${_dds} COMMAND ${_driver} farm --dds ${_dds} ${_common}
                                                --work-dir ${CMAKE_CURRENT_BINARY_DIR}/farm_${_dds})
  set_tests_properties(containers.farm_${_dds} PROPERTIES TIMEOUT 1200)
endforeach()
foreach(_role agent farm-controller)
  string(REPLACE "-" "_" _name ${_role})
  add_test(NAME containers.kill_${_name} COMMAND ${_driver} kill --role ${_role} ${_common}
                                                 --work-dir ${CMAKE_CURRENT_BINARY_DIR}/kill_${_name})
  set_tests_properties(containers.kill_${_name} PROPERTIES TIMEOUT 900)
endforeach()
# DDS Security: the compose farm (mixed vendors) with one secret per participant.
add_test(NAME containers.farm_mixed_secure COMMAND ${_driver} farm --dds mixed --secure ${_common}
                                                    --work-dir ${CMAKE_CURRENT_BINARY_DIR}/farm_mixed_secure)
set_tests_properties(containers.farm_mixed_secure PROPERTIES TIMEOUT 1200)
add_test(NAME containers.kube_play COMMAND ${_driver} kube ${_common} --work-dir
                                           ${CMAKE_CURRENT_BINARY_DIR}/kube_play)
set_tests_properties(containers.kube_play PROPERTIES TIMEOUT 1200)

foreach(_t containers.farm_cyclone containers.farm_fast containers.farm_mixed
           containers.farm_mixed_secure containers.kill_agent containers.kill_farm_controller containers.kube_play)
  set_tests_properties(${_t} PROPERTIES FIXTURES_REQUIRED containers_image RESOURCE_LOCK
                                        farm_cosim_runs)
endforeach()
set_tests_properties(
  containers.base_image containers.image containers.farm_cyclone containers.farm_fast
  containers.farm_mixed containers.farm_mixed_secure containers.kill_agent
  containers.kill_farm_controller containers.kube_play
  PROPERTIES SKIP_RETURN_CODE 77 LABELS "containers")
