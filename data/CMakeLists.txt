# The generator of the bundled sample take (data/sample_take*.csv): build/bin/generate_sample_take.
add_executable(generate_sample_take generate_sample_take.cpp)
target_link_libraries(generate_sample_take PRIVATE mocap::mocap)
target_compile_options(generate_sample_take PRIVATE -Wall -Wextra)
