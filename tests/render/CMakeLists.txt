# Tests of the render library: every test_*.cpp here forms one executable, with the synthetic
# demo data (demo_data.cpp) that the tests and the committed docs/figures share.
file(GLOB RENDER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(RENDER_TEST_SOURCES)
  subfdc_add_gtest(render_tests SOURCES ${RENDER_TEST_SOURCES}
                   ${CMAKE_CURRENT_SOURCE_DIR}/demo_data.cpp LIBS subfdc_render Threads::Threads)
  target_include_directories(render_tests PRIVATE ${PROJECT_SOURCE_DIR})
endif()

# Renderer construction under Mesa variables that break its context (GALLIUM_DRIVER=softpipe,
# MESA_GL_VERSION_OVERRIDE): each case forks a fresh process, since Mesa reads them once per
# process. Its own executable so that no test before it has loaded a driver.
subfdc_add_gtest(render_context_failure_tests
                 SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/context_failure_tests.cpp LIBS subfdc_render)
target_include_directories(render_context_failure_tests PRIVATE ${PROJECT_SOURCE_DIR})
