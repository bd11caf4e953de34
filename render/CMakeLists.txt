# render: offscreen figures (OSMesa + FreeType) written as PNG (libpng); Boost.Geometry simplifies
# dense polylines. Depends on neither sim/ nor detect/: it draws plain figure-input structs.
# Sources are every .cpp in this folder.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Freetype REQUIRED)
find_package(PNG REQUIRED)

file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(subfdc_render STATIC ${RENDER_SOURCES})
# The GL 3.3 entry points (glCreateShader, ...) are declared by <GL/glext.h> only with this
# defined before the first GL header: for the whole target, so no file's include order (or a
# unity build's concatenation) can hide them.
target_compile_definitions(subfdc_render PRIVATE GL_GLEXT_PROTOTYPES=1)
target_include_directories(subfdc_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(subfdc_render
  PRIVATE PkgConfig::OSMESA Freetype::Freetype PNG::PNG Boost::headers subfdc_warnings)
