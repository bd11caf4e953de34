# subfdc: the command-line tool over sim, detect and render (offline runs, campaigns, monitoring).
# The commands are the library subfdc_cli, so that subfdc-mpi (cluster/) runs the campaign
# commands with the same flags, checks and outputs; main.cpp is subfdc's entry point. No MPI here.
# Flags are read with flags/ (FlagReader, typed values), the toolkit subfdc-server's options use.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
if(CLI_SOURCES)
  add_library(subfdc_cli STATIC ${CLI_SOURCES})
  target_include_directories(subfdc_cli PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(subfdc_cli PUBLIC subfdc_api subfdc_experiment subfdc_flags nlohmann_json::nlohmann_json
                        PRIVATE subfdc_warnings)
  if(TARGET subfdc_detect)
    target_link_libraries(subfdc_cli PUBLIC subfdc_detect)
  endif()
  # Each *_command.cpp has its own Usage() and Parse() in an anonymous namespace: not for a unity
  # build (CMAKE_UNITY_BUILD, the sanitizer pass of scripts/test.sh).
  set_target_properties(subfdc_cli PROPERTIES UNITY_BUILD OFF)
  add_executable(subfdc ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  target_link_libraries(subfdc PRIVATE subfdc_cli subfdc_warnings)
  install(TARGETS subfdc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
