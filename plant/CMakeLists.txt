# farm_plant: turbine dynamics, inflow and turbulence, the integrator.
file(GLOB_RECURSE FARM_PLANT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER FARM_PLANT_SOURCES EXCLUDE REGEX "/service/")  # the service executable: farmsim/CMakeLists.txt
add_library(farm_plant STATIC ${FARM_PLANT_SOURCES})
target_link_libraries(farm_plant PUBLIC farm_core SUNDIALS::cvode_shared SUNDIALS::kinsol_shared
                                        SUNDIALS::nvecserial_shared
                                        SUNDIALS::sunlinsolband_shared SUNDIALS::sunmatrixband_shared PkgConfig::FFTW3)
