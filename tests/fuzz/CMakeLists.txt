# Fuzz harnesses of every parser the server exposes (see docs/reliability.md). Each harness
# fuzz_<name>.cpp defines LLVMFuzzerTestOneInput and is built twice:
#  - with SUBFDC_FUZZ=ON (clang, its own build dir): fuzz_<name>, a libFuzzer binary with ASan and
#    UBSan, to run by hand:  build-fuzz/bin/fuzz_<name> tests/fuzz/corpus/<name> -runs=1000000
#  - in the normal build: replay_<name>, the same harness with replay_main.cpp, which CTest runs
#    over tests/fuzz/corpus/<name>/ (the seeds and every crash found), with any compiler.
set(SUBFDC_FUZZ_HARNESSES run_request campaign_spec monitor_request request_params)
set(SUBFDC_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

if(SUBFDC_FUZZ)
  # The parsers (api/, and the harnesses with server/request_params.cpp) carry coverage for
  # libFuzzer and ASan + UBSan checks; the domain libraries below them (sim, detect, experiment,
  # render) are linked as plain clang builds, which keeps the fuzz build short.
  set(SUBFDC_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined
      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_compile_options(subfdc_api PRIVATE ${SUBFDC_FUZZ_FLAGS})
endif()

foreach(harness IN LISTS SUBFDC_FUZZ_HARNESSES)
  set(sources ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${harness}.cpp)
  if(harness STREQUAL "request_params")
    # Pure functions of server/: compiled in directly rather than linking httplib.
    list(APPEND sources ${PROJECT_SOURCE_DIR}/server/request_params.cpp)
  endif()
  if(SUBFDC_FUZZ)
    add_executable(fuzz_${harness} ${sources})
    target_link_libraries(fuzz_${harness} PRIVATE subfdc_api)
    target_include_directories(fuzz_${harness} PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_options(fuzz_${harness} PRIVATE ${SUBFDC_FUZZ_FLAGS})
    target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
  if(SUBFDC_BUILD_TESTS)
    add_executable(replay_${harness} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    target_link_libraries(replay_${harness} PRIVATE subfdc_api subfdc_warnings)
    target_include_directories(replay_${harness} PRIVATE ${PROJECT_SOURCE_DIR})
    set_target_properties(replay_${harness} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    add_test(NAME fuzz_replay_${harness}
             COMMAND replay_${harness} ${SUBFDC_FUZZ_CORPUS}/${harness})
    set_tests_properties(fuzz_replay_${harness} PROPERTIES TIMEOUT 120)
  endif()
endforeach()
