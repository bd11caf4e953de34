# detect: autoscaling, PCA, parallel analysis, T^2, thresholds, classification, campaign statistics.
# Knows nothing of HTTP or JSON. Sources are every .cpp in this folder.
file(GLOB DETECT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(DETECT_SOURCES)
  add_library(subfdc_detect STATIC ${DETECT_SOURCES})
  target_include_directories(subfdc_detect PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(subfdc_detect PUBLIC Eigen3::Eigen subfdc_rng subfdc_validation PRIVATE Boost::headers Spectra::Spectra subfdc_warnings)
endif()
