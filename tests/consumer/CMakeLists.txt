# A separate project that uses an installed mocap, as a user's project would.
cmake_minimum_required(VERSION 3.20)
project(mocap_consumer LANGUAGES CXX)
find_package(mocap 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mocap::mocap)
