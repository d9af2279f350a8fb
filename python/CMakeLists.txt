# The Python module `mocap` (pybind11 + NumPy) for Debian's python3: the extension _mocap
# and the package around it (python/mocap: __init__.py, the type stubs), laid out in
# build/python/mocap, so that PYTHONPATH=build/python imports it from the build tree.
# `cmake --install` puts the package into MOCAP_PYTHON_INSTALL_DIR (below the prefix).
set(package_dir ${PROJECT_BINARY_DIR}/python/mocap)
pybind11_add_module(_mocap MODULE
  src/module.cpp
  src/py_common.cpp
  src/take_py.cpp
  src/fit_py.cpp
  src/jobs_py.cpp
)
target_link_libraries(_mocap PRIVATE mocap_plots TBB::tbb)
target_compile_options(_mocap PRIVATE -Wall -Wextra)
set_target_properties(_mocap PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
foreach(file __init__.py __init__.pyi _mocap.pyi py.typed)
  configure_file(mocap/${file} ${package_dir}/${file} COPYONLY)
endforeach()

install(TARGETS _mocap LIBRARY DESTINATION ${MOCAP_PYTHON_INSTALL_DIR}/mocap COMPONENT python)
install(FILES mocap/__init__.py mocap/__init__.pyi mocap/_mocap.pyi mocap/py.typed
        DESTINATION ${MOCAP_PYTHON_INSTALL_DIR}/mocap COMPONENT python)

# The pytest suite (tests/python), from the build tree. The GIL test times two threads
# against one after the other, so it runs alone (RUN_SERIAL).
if(MOCAP_BUILD_TESTS)
  set(pytest_env
      PYTHONPATH=${PROJECT_BINARY_DIR}/python MOCAP_BIN_DIR=${PROJECT_BINARY_DIR}/bin
      MOCAP_BUILD_DIR=${PROJECT_BINARY_DIR} MOCAP_PYTHON_INSTALL_DIR=${MOCAP_PYTHON_INSTALL_DIR}
      MOCAP_SOURCE_DIR=${PROJECT_SOURCE_DIR} PYTHONDONTWRITEBYTECODE=1)
  add_test(NAME python.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --ignore=${PROJECT_SOURCE_DIR}/tests/python/test_gil.py
                   ${PROJECT_SOURCE_DIR}/tests/python)
  add_test(NAME python.gil
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python/test_gil.py)
  set_tests_properties(python.pytest python.gil PROPERTIES LABELS python ENVIRONMENT "${pytest_env}")
  set_tests_properties(python.gil PROPERTIES RUN_SERIAL TRUE)
endif()
