# scenario: the farm scenario every role loads (run header, farm, controllers, wind, references,
# the farm controller's block, the real-time fault model) and the facts derived from it.
add_library(scenario STATIC farm_scenario.cpp farm_references.cpp run_header.cpp
                            controller_model.cpp)
target_link_libraries(scenario PUBLIC core turbine_agent_control farm_controller_dispatch
                               PRIVATE PkgConfig::XXHASH)

farm_module_tests(scenario scenario)
