# Benchmarks (Google Benchmark); run them from build/bin.

# render: each figure at 1200x800 and renderer creation (uses the tests' synthetic demo data).
add_executable(render_bench render_bench.cpp ${PROJECT_SOURCE_DIR}/tests/render/demo_data.cpp)
target_include_directories(render_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(render_bench PRIVATE subfdc_render benchmark::benchmark subfdc_warnings)
