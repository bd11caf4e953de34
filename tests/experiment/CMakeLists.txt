# Tests of the experiment library: every test_*.cpp here forms one executable.
file(GLOB EXPERIMENT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(EXPERIMENT_TEST_SOURCES)
  subfdc_add_gtest(experiment_tests SOURCES ${EXPERIMENT_TEST_SOURCES} LIBS subfdc_experiment)
endif()
