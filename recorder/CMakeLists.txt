# recorder: the results of a run (series, channels, metrics) and the recorder's node and service,
# which also conducts a multi-process run (roster, Start, Stop).
file(GLOB RECORDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/results/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/node/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/service/*.cpp)
add_library(recorder STATIC ${RECORDER_SOURCES})
target_link_libraries(recorder PUBLIC scenario plant turbine_agent_control farm_controller_dispatch
                                      transport nlohmann_json::nlohmann_json
                               PRIVATE PkgConfig::XXHASH)

farm_module_tests(recorder recorder)
