cmake_minimum_required(VERSION 3.20)
project(mocap VERSION 0.1.0 DESCRIPTION "Motion-capture cleanup and editing on space-time curves"
        LANGUAGES CXX)

option(MOCAP_BUILD_TOOLS "Build the mocap command-line program" ON)
option(MOCAP_BUILD_TESTS "Build the unit tests (GoogleTest, run by CTest)" ON)
option(MOCAP_BUILD_BENCH "Build the benchmarks in bench/ (Google Benchmark)" ON)
option(MOCAP_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only; see scripts/fuzz.sh)" OFF)
# The Python module (python/): AUTO builds it when pybind11 and NumPy are there for
# MOCAP_PYTHON (Debian's python3; the python3 first on PATH may be another build).
set(MOCAP_BUILD_PYTHON AUTO CACHE STRING "Build the Python module `mocap` (ON, OFF or AUTO)")
set(MOCAP_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable lands in build/bin (the `build/bin/mocap` path is a contract).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
# The cleanup fits a take's markers in parallel; mocap batch runs takes on worker threads.
find_package(TBB REQUIRED)

add_subdirectory(libmocap)
if(MOCAP_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
  find_package(fmt REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  add_subdirectory(tools)
  add_subdirectory(data)
endif()
# The Python module binds the tool's jobs (tools/mocap), so it needs the tools.
set(mocap_python_enabled OFF)
if(MOCAP_BUILD_TOOLS AND NOT MOCAP_BUILD_PYTHON STREQUAL "OFF")
  set(Python_EXECUTABLE ${MOCAP_PYTHON})
  find_package(Python 3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG QUIET)
  set(mocap_numpy_found OFF)
  if(Python_FOUND)
    execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy"
                    RESULT_VARIABLE numpy_missing OUTPUT_QUIET ERROR_QUIET)
    if(numpy_missing EQUAL 0)
      set(mocap_numpy_found ON)
    endif()
  endif()
  if(Python_FOUND AND pybind11_FOUND AND mocap_numpy_found)
    set(mocap_python_enabled ON)
  elseif(MOCAP_BUILD_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "MOCAP_BUILD_PYTHON=ON needs ${MOCAP_PYTHON} with pybind11 and NumPy "
                        "(Debian: pybind11-dev python3-dev python3-numpy)")
  else()
    message(STATUS "mocap: the Python module is not built (needs pybind11-dev, python3-dev and "
                   "python3-numpy for ${MOCAP_PYTHON})")
  endif()
endif()
if(mocap_python_enabled)
  # Debian's python3 looks in PREFIX/lib/python3.X/dist-packages (/usr/local by default).
  set(MOCAP_PYTHON_INSTALL_DIR
      lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
      CACHE STRING "Where `cmake --install` puts the Python package, below the prefix")
endif()
# What the tests and the benchmarks share, as one library: the seeded generators, the gap
# harness and the real data's location (tests/*.h, tests/fill_harness.cpp). The
# benchmarks reach nothing else of the tests, and the tests' own files stay theirs.
if(MOCAP_BUILD_TESTS OR MOCAP_BUILD_BENCH)
  add_library(mocap_testkit STATIC tests/fill_harness.cpp)
  target_include_directories(mocap_testkit PUBLIC ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(mocap_testkit PUBLIC mocap::mocap)
  target_compile_definitions(mocap_testkit PUBLIC MOCAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(MOCAP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(MOCAP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(MOCAP_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
# After the tests, so that CTest has testing enabled for the module's tests.
if(mocap_python_enabled)
  add_subdirectory(python)
endif()
