# API contract tests (Node's test runner, ajv, @readme/openapi-parser) and the linters of the page
# and the document (ESLint, Spectral; lint.test.js): they start the built subfdc-server on free
# loopback ports. scripts/test.sh runs `npm ci` here first.
find_program(SUBFDC_NODE node)
if(SUBFDC_NODE)
  add_test(NAME contract_tests COMMAND ${SUBFDC_NODE} --test
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  # Alone, as connections_slow_clients is: faults.test.js asks /healthz to answer within 100 ms
  # while slow clients hold connections, which measures the server only when no neighbour (the
  # browser test's Chromium, mpirun's ranks) takes both cores; beside them 3 of 27 probes of a
  # CI run took over 100 ms.
  set_tests_properties(contract_tests PROPERTIES
    ENVIRONMENT "SUBFDC_SERVER_BIN=$<TARGET_FILE:subfdc-server>"
    TIMEOUT 300 RUN_SERIAL TRUE)
else()
  message(WARNING "node not found: the API contract tests are not registered")
endif()

# The page at / in headless Chromium, and in Firefox where it is installed (browser/page.js,
# puppeteer-core). Its screenshot after the run goes to the build tree; docs/figures/page.png is a
# copy of it (scripts/make-figures.sh).
find_program(SUBFDC_CHROMIUM chromium)
find_program(SUBFDC_FIREFOX NAMES firefox-esr firefox)
if(SUBFDC_NODE AND SUBFDC_CHROMIUM)
  set(browser_env
    "SUBFDC_SERVER_BIN=$<TARGET_FILE:subfdc-server>"
    "SUBFDC_CHROMIUM=${SUBFDC_CHROMIUM}"
    "SUBFDC_PAGE_SCREENSHOT=${CMAKE_BINARY_DIR}/page.png")
  if(SUBFDC_FIREFOX)
    list(APPEND browser_env "SUBFDC_FIREFOX=${SUBFDC_FIREFOX}")
  else()
    message(STATUS "firefox not found: the browser test runs in Chromium only")
  endif()
  add_test(NAME browser_tests COMMAND ${SUBFDC_NODE} --test browser/page.js
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(browser_tests PROPERTIES ENVIRONMENT "${browser_env}" TIMEOUT 180
                                                LABELS browser)
else()
  message(STATUS "node or chromium not found: the browser test of the page is not registered")
endif()
