# Tests of the JSON contract library: every test_*.cpp here forms one executable.
file(GLOB API_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(API_TEST_SOURCES)
  subfdc_add_gtest(api_tests SOURCES ${API_TEST_SOURCES} LIBS subfdc_api)
endif()
