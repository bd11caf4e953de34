# Benchmarks (Google Benchmark); run them from build/bin.
