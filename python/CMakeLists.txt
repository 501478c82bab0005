# swarmsim for Python (issue 25): the pybind11 module swarmsim._core, built beside a copy of the
# pure-Python package, so that PYTHONPATH=build/python makes `import swarmsim` work.
find_package(pybind11 CONFIG REQUIRED)
# NO_EXTRAS: no -flto, whose serial link step costs the build more than it gains two small files.
pybind11_add_module(swarmsim_python NO_EXTRAS module.cpp vec_env.cpp)
set_target_properties(swarmsim_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/swarmsim)
target_link_libraries(swarmsim_python PRIVATE swarmsim_cli swarmsim_student)
configure_file(swarmsim/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/swarmsim/__init__.py COPYONLY)

# Under the sanitizers the module needs libasan preloaded into an uninstrumented interpreter;
# the C++ it wraps is covered by the GoogleTest suites there.
if(SWARMSIM_BUILD_TESTS AND Python3_EXECUTABLE AND NOT SWARMSIM_SANITIZE)
  add_test(NAME python_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};SWARMSIM_SOURCE_DIR=${SWARMSIM_ROOT};SWARMSIM_CLI=$<TARGET_FILE:swarmsim>")
endif()
