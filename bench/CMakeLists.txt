# Benchmarks (Google Benchmark): build/bin/<name>_bench. See README, "Benchmarks".
foreach(name curve c3d fit)
  add_executable(${name}_bench ${name}_bench.cpp)
  target_link_libraries(${name}_bench PRIVATE mocap::mocap benchmark::benchmark)
endforeach()
