# flags: the command-line toolkit of subfdc (cli/) and subfdc-server (server/): the flag walker
# (`--flag value`, `--flag=value`, bare switches), typed values with range checks whose messages
# name the flag, the value and the rule, and option tables whose help prints each default from
# the default value itself. Its own folder so that both tools link it and neither depends on the
# other. Knows nothing of subfdc's libraries, HTTP or JSON: the standard library only.
add_library(subfdc_flags STATIC flag_reader.cpp)
target_include_directories(subfdc_flags PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(subfdc_flags PRIVATE subfdc_warnings)
