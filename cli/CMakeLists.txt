# subfdc: the command-line tool over sim, detect and render (offline runs, campaigns, monitoring).
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(CLI_SOURCES)
  add_executable(subfdc ${CLI_SOURCES})
  target_link_libraries(subfdc PRIVATE subfdc_api subfdc_experiment nlohmann_json::nlohmann_json subfdc_warnings)
  if(TARGET subfdc_detect)
    target_link_libraries(subfdc PRIVATE subfdc_detect)
  endif()
  # Each *_command.cpp has its own Usage() and Parse() in an anonymous namespace: not for a unity
  # build (CMAKE_UNITY_BUILD, the sanitizer pass of scripts/test.sh).
  set_target_properties(subfdc PROPERTIES UNITY_BUILD OFF)
  install(TARGETS subfdc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
