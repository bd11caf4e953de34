# docs/architecture.md's tables against the CMakeLists.txt files and the #includes of every
# library (text only: nothing needs to be built).
if(SUBFDC_SCIPY_PYTHON)
  add_test(NAME docs.architecture_is_current
           COMMAND ${SUBFDC_SCIPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_architecture.py
                   --root ${PROJECT_SOURCE_DIR})
endif()
