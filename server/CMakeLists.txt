# subfdc-server: the HTTP/JSON service over api/ (cpp-httplib, prometheus-cpp core). Hosting only:
# requests, jobs on a bounded worker pool (kept in SQLite), streams, cached artifacts, metrics,
# limits, and the browser page's files (web/); its options are read with flags/ (the toolkit
# subfdc's commands use too). Everything but main.cpp forms subfdc_server_core, which
# tests/server links. pkg-config also gives the CPPHTTPLIB_* defines the library was built with
# (docs/design-notes.md#cpp-httplib).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)  # durable jobs (server/job_database.h)

file(GLOB SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(subfdc_server_core STATIC ${SERVER_SOURCES})
target_include_directories(subfdc_server_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(subfdc_server_core
  PUBLIC subfdc_api subfdc_web PkgConfig::HTTPLIB prometheus-cpp::core SQLite::SQLite3 Threads::Threads
  PRIVATE subfdc_flags subfdc_warnings)

add_executable(subfdc-server main.cpp)
target_link_libraries(subfdc-server PRIVATE subfdc_server_core subfdc_warnings)
install(TARGETS subfdc-server RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
