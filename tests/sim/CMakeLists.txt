# Tests of the sim library: every test_*.cpp here forms one executable.
file(GLOB SIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(SIM_TEST_SOURCES)
  subfdc_add_gtest(sim_tests SOURCES ${SIM_TEST_SOURCES} LIBS subfdc_sim)
endif()
