# Benchmarks (Google Benchmark); run them from build/bin.

add_executable(detect_bench detect_bench.cpp)
target_link_libraries(detect_bench PRIVATE subfdc_detect benchmark::benchmark subfdc_warnings)

# render: each figure at 1200x800 with PNG, new and former path, and renderer creation (the tests'
# synthetic demo data); PNG settings on the committed docs/figures.
add_executable(render_bench render_bench.cpp ${PROJECT_SOURCE_DIR}/tests/render/demo_data.cpp)
target_include_directories(render_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(render_bench PRIVATE SUBFDC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(render_bench PRIVATE subfdc_render benchmark::benchmark subfdc_warnings)

# Numerical building blocks of sim/: one CVODE sample (Restart + AdvanceTo 0.125 s), DARE / LQR.
add_executable(numerics_bench numerics_bench.cpp)
target_link_libraries(numerics_bench PRIVATE subfdc_sim benchmark::benchmark subfdc_warnings)

# sim: one 1000 s paper run with both vehicles, with and without detection.
add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE subfdc_experiment benchmark::benchmark subfdc_warnings)

# The experiment's costs (rhs, one sample per integrator, one run, sweeps naive vs branching).
add_executable(campaign_bench campaign_bench.cpp)
target_link_libraries(campaign_bench PRIVATE subfdc_experiment benchmark::benchmark subfdc_warnings)

# subfdc-bench-sweeps: B.1 + B.2 by the branching path, medians of repetitions, and the naive path
# on a subset for the speed-up ratio (docs/performance.md).
add_executable(subfdc-bench-sweeps sweeps_bench.cpp)
target_link_libraries(subfdc-bench-sweeps PRIVATE subfdc_experiment subfdc_warnings)
