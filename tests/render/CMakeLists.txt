# Tests of the render library: every test_*.cpp here forms one executable, with the synthetic
# demo data (demo_data.cpp) that the tests and the committed docs/figures share.
file(GLOB RENDER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(RENDER_TEST_SOURCES)
  subfdc_add_gtest(render_tests SOURCES ${RENDER_TEST_SOURCES}
                   ${CMAKE_CURRENT_SOURCE_DIR}/demo_data.cpp LIBS subfdc_render Threads::Threads)
  target_include_directories(render_tests PRIVATE ${PROJECT_SOURCE_DIR})
endif()
