# api: the JSON contract of the service. JSON <-> domain (wire units in every field name, SI
# inside), RFC 9457 problems, and the OpenAPI 3.1 document (api/openapi.json, the source of
# truth) compiled in as text. Sources are every .cpp in this folder plus the generated document.
file(GLOB API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(SUBFDC_OPENAPI_FILE ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SUBFDC_OPENAPI_FILE})
file(READ ${SUBFDC_OPENAPI_FILE} SUBFDC_OPENAPI_TEXT)
configure_file(openapi_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_text.cpp @ONLY)

add_library(subfdc_api STATIC ${API_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/openapi_text.cpp)
target_include_directories(subfdc_api PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(subfdc_api PUBLIC subfdc_experiment nlohmann_json::nlohmann_json
                      PRIVATE subfdc_warnings)
# The document is longer than the 64 KiB string literal ISO C++ guarantees; GCC takes it.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/openapi_text.cpp PROPERTIES
  COMPILE_OPTIONS -Wno-overlength-strings)
