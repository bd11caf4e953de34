# sim: the NPS AUV II vehicle, its autopilot, the reference maneuver, faults and noise.
# Knows nothing of HTTP or JSON. Sources are every .cpp in this folder.
file(GLOB SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(subfdc_sim STATIC ${SIM_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/environment.h)
set_target_properties(subfdc_sim PROPERTIES LINKER_LANGUAGE CXX)
target_include_directories(subfdc_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(subfdc_sim
  PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunmatrixdense_shared ${SLICOT_LIBRARY} subfdc_warnings)
