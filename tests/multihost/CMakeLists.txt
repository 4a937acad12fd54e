# tests/multihost: the deployment of a run across hosts, in tests/CMakeLists.txt with
# add_subdirectory(multihost).
#
#   multihost.<case>      tests/multihost/run_multihost_test.py: plant, farm controller, each
#                         agent and the recorder in network namespaces of their own, joined by veth
#                         pairs and a bridge; DDS discovery by --network peers across them; the
#                         output_hash must equal the in-process run's. Root only: skipped (exit 77)
#                         where namespaces cannot be made.
#   multihost.deploy_<kind>  the output of `farmsim deploy compose|k8s` run as generated, each
#                         container (compose service, Kubernetes pod) in a namespace of its own,
#                         through the image's entrypoint; same output_hash as in-process. Skipped
#                         without root, python3-yaml or farmsim's `deploy` command.
#   deploy.entrypoint     the image's entrypoint and health check (deploy/docker), without Docker.
#   deploy.compose_config the generated compose file through Docker Compose's `config`.
#   deploy.docker_image   builds deploy/docker/Dockerfile and runs the image (a 3-turbine farm
#                         from `farmsim deploy compose` when Docker Compose exists); skipped
#                         (exit 77) where no Docker engine answers.
find_program(MULTIHOST_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT MULTIHOST_PYTHON)
  find_program(MULTIHOST_PYTHON python3 REQUIRED)
endif()

foreach(_case cyclone plant_fast_agents_cyclone realtime_link_cut)
  add_test(
    NAME multihost.${_case}
    COMMAND
      ${MULTIHOST_PYTHON} -B ${CMAKE_CURRENT_SOURCE_DIR}/run_multihost_test.py --case ${_case}
      --bin-dir $<TARGET_FILE_DIR:farmsim> --source-dir ${CMAKE_SOURCE_DIR} --work-dir
      ${CMAKE_CURRENT_BINARY_DIR}/multihost_${_case} --timeout-s 600)
  # The script's own deadline (600 s) ends the run and cleans up before CTest's does.
  set_tests_properties(
    multihost.${_case}
    PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 RESOURCE_LOCK farm_cosim_runs LABELS
               "multihost;dds")
endforeach()

# The generated deployment itself (farmsim deploy compose|k8s, 3 turbines, plant and farm
# controller on Fast DDS), each container a namespace, through the image's entrypoint.
foreach(_kind compose k8s)
  add_test(
    NAME multihost.deploy_${_kind}
    COMMAND
      ${MULTIHOST_PYTHON} -B ${CMAKE_CURRENT_SOURCE_DIR}/run_deploy_in_namespaces.py --kind
      ${_kind} --bin-dir $<TARGET_FILE_DIR:farmsim> --source-dir ${CMAKE_SOURCE_DIR} --work-dir
      ${CMAKE_CURRENT_BINARY_DIR}/deploy_${_kind} --timeout-s 600)
  set_tests_properties(
    multihost.deploy_${_kind}
    PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 RESOURCE_LOCK farm_cosim_runs LABELS
               "multihost;deploy;dds")
endforeach()

add_test(NAME deploy.entrypoint COMMAND ${MULTIHOST_PYTHON} -B
                                        ${CMAKE_CURRENT_SOURCE_DIR}/test_container_entrypoint.py
                                        --docker-dir ${CMAKE_SOURCE_DIR}/deploy/docker)
set_tests_properties(deploy.entrypoint PROPERTIES TIMEOUT 120 LABELS "deploy")

add_test(
  NAME deploy.docker_image
  COMMAND ${MULTIHOST_PYTHON} -B ${CMAKE_CURRENT_SOURCE_DIR}/test_docker_image.py --source-dir
          ${CMAKE_SOURCE_DIR} --farmsim $<TARGET_FILE:farmsim> --work-dir
          ${CMAKE_CURRENT_BINARY_DIR}/docker_image)
set_tests_properties(deploy.docker_image PROPERTIES TIMEOUT 3600 SKIP_RETURN_CODE 77 LABELS
                                                    "deploy;docker")

# The generated compose file, checked by Docker Compose's own `config` (no engine needed);
# skipped without Compose or before farmsim has its `deploy` command.
add_test(NAME deploy.compose_config
         COMMAND ${MULTIHOST_PYTHON} -B ${CMAKE_CURRENT_SOURCE_DIR}/test_compose_config.py --farmsim
                 $<TARGET_FILE:farmsim> --source-dir ${CMAKE_SOURCE_DIR})
set_tests_properties(deploy.compose_config PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS
                                                      "deploy")
