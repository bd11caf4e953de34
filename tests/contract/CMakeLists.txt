# API contract tests (Node's test runner, ajv, @readme/openapi-parser): they start the built
# subfdc-server on free loopback ports. scripts/test.sh runs `npm ci` here first.
find_program(SUBFDC_NODE node)
if(SUBFDC_NODE)
  add_test(NAME contract_tests COMMAND ${SUBFDC_NODE} --test
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(contract_tests PROPERTIES
    ENVIRONMENT "SUBFDC_SERVER_BIN=$<TARGET_FILE:subfdc-server>"
    TIMEOUT 300)
else()
  message(WARNING "node not found: the API contract tests are not registered")
endif()
