# Benchmarks (Google Benchmark); run them from build/bin.

if(TARGET subfdc_detect)
  add_executable(detect_bench detect_bench.cpp)
  target_link_libraries(detect_bench PRIVATE subfdc_detect benchmark::benchmark subfdc_warnings)
endif()
