# farm_plant: turbine dynamics, inflow and turbulence, the integrator.
file(GLOB_RECURSE FARM_PLANT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER FARM_PLANT_SOURCES EXCLUDE REGEX "/service/")  # the service executable: farmsim/CMakeLists.txt
list(FILTER FARM_PLANT_SOURCES EXCLUDE REGEX "/tests/")  # plant_tests: tests/CMakeLists.txt
add_library(farm_plant STATIC ${FARM_PLANT_SOURCES})
target_link_libraries(farm_plant PUBLIC farm_core SUNDIALS::cvode_shared SUNDIALS::kinsol_shared
                                        SUNDIALS::nvecserial_shared
                                        SUNDIALS::sunlinsolband_shared SUNDIALS::sunmatrixband_shared PkgConfig::FFTW3)

if(FARM_BUILD_TESTS)
  # The root calls enable_testing() after its add_subdirectory() lines; a directory only writes
  # its tests into CTest when testing is enabled in it, so enable it here too (idempotent).
  enable_testing()
  add_subdirectory(tests)
endif()
