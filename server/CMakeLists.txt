# subfdc-server: the HTTP/JSON service over api/ (cpp-httplib, prometheus-cpp core). Hosting only:
# requests, jobs on a bounded worker pool, streams, cached artifacts, metrics, limits.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(prometheus-cpp CONFIG REQUIRED)

file(GLOB SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(subfdc-server ${SERVER_SOURCES})
target_include_directories(subfdc-server PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(subfdc-server PRIVATE subfdc_api PkgConfig::HTTPLIB prometheus-cpp::core
                      Threads::Threads subfdc_warnings)
install(TARGETS subfdc-server RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
