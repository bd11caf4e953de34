# Tests of the detect library: every test_*.cpp here forms one executable.
file(GLOB DETECT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(DETECT_TEST_SOURCES)
  subfdc_add_gtest(detect_tests SOURCES ${DETECT_TEST_SOURCES} LIBS subfdc_detect)
endif()

# `subfdc monitor` against the independent numpy/scipy reference (t2_reference.py), and its
# handling of bad input. Both need the CLI and Debian's python3 with numpy and scipy.
if(TARGET subfdc AND SUBFDC_SCIPY_PYTHON)
  add_test(NAME detect.monitor_vs_scipy_reference
           COMMAND ${SUBFDC_SCIPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/monitor_vs_reference.py
                   $<TARGET_FILE:subfdc> ${CMAKE_CURRENT_BINARY_DIR}/monitor_vs_reference)
  add_test(NAME detect.monitor_bad_input
           COMMAND ${SUBFDC_SCIPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/monitor_bad_input.py
                   $<TARGET_FILE:subfdc> ${CMAKE_CURRENT_BINARY_DIR}/monitor_bad_input)
endif()
