# Text-only checks of the documentation (nothing needs to be built): docs/architecture.md's tables
# against the CMakeLists.txt files and the #includes of every library, and every reference to a
# section of a Markdown file (`docs/design-notes.md#vehicle-length`) against its headings.
if(SUBFDC_SCIPY_PYTHON)
  add_test(NAME docs.architecture_is_current
           COMMAND ${SUBFDC_SCIPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_architecture.py
                   --root ${PROJECT_SOURCE_DIR})
  add_test(NAME docs.section_references_resolve
           COMMAND ${SUBFDC_SCIPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_anchors.py
                   --root ${PROJECT_SOURCE_DIR})
endif()
