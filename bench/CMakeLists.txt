# Benchmarks (Google Benchmark): build/bin/<name>_bench. See docs/benchmarks.md. They use
# the installed library's headers, the tests' shared kit (mocap_testkit: the seeded track
# generator, the gap harness), the tool's job library (clean_bench's picture set) and the
# tool's malloc set-up (mocap_huge_pages), each as a target.
foreach(name curve c3d fit edit clean fill)
  add_executable(${name}_bench ${name}_bench.cpp)
  target_link_libraries(${name}_bench PRIVATE mocap::mocap mocap_huge_pages benchmark::benchmark)
endforeach()
foreach(name fit edit clean fill)
  target_link_libraries(${name}_bench PRIVATE mocap_testkit)
endforeach()
target_link_libraries(clean_bench PRIVATE mocap_plots)
# The library call mocap.fit wraps, on a take file (bench/python_fit_bench.py).
add_executable(fit_take_bench fit_take_bench.cpp)
target_link_libraries(fit_take_bench PRIVATE mocap::mocap benchmark::benchmark)
# mocap view's latency: the viewer's library (tools/view) and the seeded walk generator.
add_executable(view_bench view_bench.cpp)
target_link_libraries(view_bench PRIVATE mocap_view mocap_testkit mocap_huge_pages benchmark::benchmark)
# A whole skeleton's time scale written as BVH (the tool's job library: bvh_edit.h).
add_executable(skeleton_bench skeleton_bench.cpp)
target_link_libraries(skeleton_bench PRIVATE mocap_plots mocap_huge_pages benchmark::benchmark)
target_compile_definitions(skeleton_bench PRIVATE MOCAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The cleanup of the CMU BVH walks (the roots' positions, every joint's rotations).
add_executable(bvh_clean_bench bvh_clean_bench.cpp)
target_link_libraries(bvh_clean_bench PRIVATE mocap::mocap mocap_huge_pages benchmark::benchmark)
target_compile_definitions(bvh_clean_bench PRIVATE MOCAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
