# Benchmarks (Google Benchmark): build/bin/<name>_bench. See docs/benchmarks.md.
foreach(name curve c3d fit edit clean)
  add_executable(${name}_bench ${name}_bench.cpp)
  target_link_libraries(${name}_bench PRIVATE mocap::mocap benchmark::benchmark)
endforeach()
# fit_bench and edit_bench draw their input from the tests' seeded track generator.
target_include_directories(fit_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(edit_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(clean_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(clean_bench PRIVATE mocap_jobs)
# fill_bench: gaps punched into the real capture files, CleanTake's fills scored beside a
# linear fill and a local cubic (the harness in tests/fill_harness.cpp, shared with
# fill_harness_test).
add_executable(fill_bench fill_bench.cpp ${PROJECT_SOURCE_DIR}/tests/fill_harness.cpp)
target_link_libraries(fill_bench PRIVATE mocap::mocap benchmark::benchmark)
target_include_directories(fill_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(fill_bench PRIVATE MOCAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
