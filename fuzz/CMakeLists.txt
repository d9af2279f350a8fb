# libFuzzer targets, one per reader (clang; see scripts/fuzz.sh). The library is compiled with
# -fsanitize=fuzzer-no-link,address,undefined through CMAKE_CXX_FLAGS by that script.
foreach(name c3d trc bvh csv)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE mocap::mocap)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
