# Tests of the detect library: every test_*.cpp here forms one executable.
file(GLOB DETECT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(DETECT_TEST_SOURCES)
  subfdc_add_gtest(detect_tests SOURCES ${DETECT_TEST_SOURCES} LIBS subfdc_detect)
endif()
