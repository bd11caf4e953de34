# Unit tests, one folder per library; each registers its GoogleTest cases with CTest.
set(SUBFDC_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
# Debian's numpy and scipy are for /usr/bin/python3 only
# (docs/design-notes.md#python-for-the-reference-tests).
find_program(SUBFDC_SCIPY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)

# Adds a GoogleTest executable NAME from SOURCES linked with LIBS, discovered by CTest.
function(subfdc_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main subfdc_warnings)
  target_compile_definitions(${name} PRIVATE
    SUBFDC_TEST_DATA_DIR="${SUBFDC_TEST_DATA_DIR}"
    SUBFDC_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    SUBFDC_SCIPY_PYTHON="${SUBFDC_SCIPY_PYTHON}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(sim)
add_subdirectory(detect)
add_subdirectory(render)
add_subdirectory(experiment)
add_subdirectory(api)
add_subdirectory(flags)
add_subdirectory(cli)
add_subdirectory(cluster)
add_subdirectory(server)
add_subdirectory(contract)
add_subdirectory(connections)
add_subdirectory(fuzz)
add_subdirectory(docs)
