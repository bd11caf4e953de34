# Benchmarks (Google Benchmark); run them from build/bin.

# Numerical building blocks of sim/: one CVODE sample (Restart + AdvanceTo 0.125 s), DARE / LQR.
add_executable(numerics_bench numerics_bench.cpp)
target_link_libraries(numerics_bench PRIVATE subfdc_sim benchmark::benchmark subfdc_warnings)
