# rng: the seeded random generator shared by sim (measurement noise) and detect (parallel
# analysis). Header-only.
add_library(subfdc_rng INTERFACE)
target_include_directories(subfdc_rng INTERFACE ${PROJECT_SOURCE_DIR})
