# sim: the NPS AUV II vehicle, its autopilot, the reference maneuver, faults, sensor models and
# model mismatch.
# Knows nothing of HTTP or JSON. Sources are every .cpp in this folder, plus the vehicle
# definition data file compiled in as text.
file(GLOB SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(SUBFDC_VEHICLE_FILE ${CMAKE_CURRENT_SOURCE_DIR}/data/npsauv2.vehicle)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SUBFDC_VEHICLE_FILE})
file(READ ${SUBFDC_VEHICLE_FILE} SUBFDC_VEHICLE_TEXT)
configure_file(npsauv2_vehicle_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/npsauv2_vehicle_text.cpp @ONLY)

add_library(subfdc_sim STATIC ${SIM_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/npsauv2_vehicle_text.cpp)
# The vehicle's right-hand side and the integrator step are the simulation's hot path; -O3 takes
# 5-7 % off a sample. No fast-math, and the x86-64 target has no FMA to contract a * b + c into,
# so every floating-point operation is as at -O2. The libraries are position-independent
# (CMAKE_POSITION_INDEPENDENT_CODE) but only ever linked into executables, so no symbol of theirs
# can be interposed: -fno-semantic-interposition lets GCC inline a public function into its
# callers in the same file, as the flattened right-hand sides need.
target_compile_options(subfdc_sim PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O3>
                       -fno-semantic-interposition)
target_include_directories(subfdc_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(subfdc_sim
  PUBLIC Eigen3::Eigen subfdc_rng subfdc_validation
  PRIVATE Boost::headers SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunmatrixdense_shared ${SLICOT_LIBRARY} subfdc_warnings)
# The CVODE backend's handles are members of its Impl typed in an anonymous namespace; GCC's
# -Wsubobject-linkage accepts that only in a main source file, so a unity build
# (CMAKE_UNITY_BUILD) compiles it alone.
set_source_files_properties(cvode_backend.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
