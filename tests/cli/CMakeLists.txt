# End-to-end tests of the subfdc command-line tool (Python's unittest driving the built binary).
if(TARGET subfdc)
  add_test(NAME cli.end_to_end
           COMMAND ${SUBFDC_SCIPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py $<TARGET_FILE:subfdc>)
  set_tests_properties(cli.end_to_end PROPERTIES TIMEOUT 600)
endif()
