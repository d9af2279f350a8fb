# Benchmarks (Google Benchmark): build/bin/curve_bench. See README, "Benchmarks".
add_executable(curve_bench curve_bench.cpp)
target_link_libraries(curve_bench PRIVATE mocap::mocap benchmark::benchmark)
