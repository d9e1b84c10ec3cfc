# python/: the liegraph Python module, on pybind11 and numpy. It owns the
# bindings only (the Lie core, graphs and files, generation, solving,
# metrics); every computation is the C++ library's. The package is laid out in
# the build tree as <build>/python/liegraph (importable with
# PYTHONPATH=<build>/python) and installed where the chosen Python finds it:
#
#   liegraph_module.cc     the module, its exceptions and the shared helpers
#                          (bindings.h)
#   lie_bindings.cc        so3, se3, so2, se2 (vectorised) and the SE3 type
#   graph_arrays.h         how poses look as numpy rows (per group)
#   graph_bindings.cc      PoseGraph/PoseGraph2D as arrays, g2o/TUM files,
#                          generation
#   solve_bindings.cc      solve() and the metrics
#   liegraph/__init__.py   the Python layer: solve()'s signature, SolveReport,
#                          Ctrl-C; __init__.pyi the type stubs
#   liegraph/_view.py      view(): an interactive HTML page of a graph (plotly);
#                          _view.js the page's script
#
# Debian's /usr/bin/python3 (with python3-numpy) is the default: the python3
# first on PATH may be a bare interpreter without numpy.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "liegraph: no Python module (needs pybind11-dev and python3-dev)")
  set(LIEGRAPH_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()
set(LIEGRAPH_PYTHON_MODULE ON PARENT_SCOPE)

set(package_dir "${PROJECT_BINARY_DIR}/python/liegraph")
pybind11_add_module(liegraph_python MODULE
  liegraph_module.cc lie_bindings.cc graph_bindings.cc solve_bindings.cc)
set_target_properties(liegraph_python PROPERTIES
  OUTPUT_NAME _liegraph
  LIBRARY_OUTPUT_DIRECTORY "${package_dir}")
target_link_libraries(liegraph_python PRIVATE liegraph_solve_report Threads::Threads)
liegraph_warnings(liegraph_python)
foreach(file __init__.py __init__.pyi _view.py _view.js so3.pyi se3.pyi so2.pyi se2.pyi
             py.typed)
  configure_file(liegraph/${file} "${package_dir}/${file}" COPYONLY)
endforeach()

# Where `cmake --install` puts the package: site-packages relative to the
# prefix, which Debian's python3 searches for the prefix /usr/local
# (/usr/local/lib/python3.X/dist-packages); for another prefix add the
# folder to PYTHONPATH.
set(LIEGRAPH_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the liegraph package (relative to the prefix)")
if(LIEGRAPH_INSTALL)
  install(TARGETS liegraph_python LIBRARY DESTINATION "${LIEGRAPH_PYTHON_INSTALL_DIR}/liegraph")
  install(FILES liegraph/__init__.py liegraph/__init__.pyi liegraph/_view.py
                liegraph/_view.js liegraph/so3.pyi
                liegraph/se3.pyi liegraph/so2.pyi liegraph/se2.pyi liegraph/py.typed
          DESTINATION "${LIEGRAPH_PYTHON_INSTALL_DIR}/liegraph")
endif()

# The pytest suite (python/tests), one ctest test per file, label python.
# lie_reference prints the C++ core's values for test_lie.py.
if(LIEGRAPH_BUILD_TESTS)
  add_executable(liegraph_python_lie_reference tests/lie_reference.cc)
  target_link_libraries(liegraph_python_lie_reference PRIVATE liegraph::lie)
  liegraph_warnings(liegraph_python_lie_reference)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest, numpy"
                  RESULT_VARIABLE pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(pytest_missing)
    message(STATUS "liegraph: no Python tests (needs python3-pytest and python3-numpy)")
  else()
    file(GLOB python_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py")
    foreach(test_file ${python_tests})
      get_filename_component(test_name ${test_file} NAME_WE)
      add_test(NAME python.${test_name}
               COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider ${test_file})
      set(labels python)
      if(test_name MATCHES "browser")
        set(labels "python;slow")
      endif()
      set_tests_properties(python.${test_name} PROPERTIES LABELS "${labels}"
          TIMEOUT ${LIEGRAPH_TEST_TIMEOUT} ENVIRONMENT
          "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LIEGRAPH_BINARY_DIR=${PROJECT_BINARY_DIR};LIEGRAPH_SOURCE_DIR=${PROJECT_SOURCE_DIR};LIEGRAPH_DATASETS_DIR=${LIEGRAPH_DATASETS_DIR};MPLBACKEND=Agg")
    endforeach()
    # docs/python.md's example runs (and plots, without a display).
    add_test(NAME python.example_compare_parametrizations
             COMMAND "${Python3_EXECUTABLE}"
                     "${PROJECT_SOURCE_DIR}/examples/python/compare_parametrizations.py"
                     "${CMAKE_CURRENT_BINARY_DIR}/compare_parametrizations.png")
    set_tests_properties(python.example_compare_parametrizations PROPERTIES LABELS python
        TIMEOUT ${LIEGRAPH_TEST_TIMEOUT} ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg")
  endif()
endif()
