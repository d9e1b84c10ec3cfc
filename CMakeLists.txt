cmake_minimum_required(VERSION 3.16)
project(LieGraph VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Pose-graph estimation on Lie-group parametrizations")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" LIEGRAPH_IS_TOP_LEVEL)
if(LIEGRAPH_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(LIEGRAPH_BUILD_TESTS "Build the GoogleTest suite" ${LIEGRAPH_IS_TOP_LEVEL})
option(LIEGRAPH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${LIEGRAPH_IS_TOP_LEVEL})
option(LIEGRAPH_BUILD_TOOLS "Build liegraph_solve and liegraph_generate" ON)
option(LIEGRAPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LIEGRAPH_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(LIEGRAPH_INSTALL "Generate the install rules" ${LIEGRAPH_IS_TOP_LEVEL})
# The Python module (python/): built when pybind11 and Python's headers are
# found (Debian: pybind11-dev, python3-dev), skipped with a message otherwise.
option(LIEGRAPH_BUILD_PYTHON "Build the liegraph Python module" ON)

if(LIEGRAPH_BUILD_TESTS)
  # CTest's module (before any folder adds tests: python/ does) gives every
  # test ctest's default timeout; liegraph_test sets its own.
  include(CTest)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(LieGraphHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(spectra 1.0 REQUIRED)
find_package(gflags REQUIRED)
find_package(glog REQUIRED)
find_package(Threads REQUIRED)

# Most of a solve is CHOLMOD's supernodal factorisation, i.e. BLAS dgemm/dsyrk.
# Debian's Ceres puts ATLAS's libf77blas on every link line, and its symbols
# win over whatever libblas.so.3 the system selects; liegraph::solver links
# the serial OpenBLAS ahead of Ceres so that CHOLMOD uses it (ATLAS instead:
# sphere2500 0.30 -> 0.39 s, torus3D 0.76 -> 1.05 s; bench/report.md, BLAS
# levers). Turn the option off to keep Ceres' BLAS.
option(LIEGRAPH_USE_OPENBLAS "Link the serial OpenBLAS ahead of Ceres' BLAS" ON)
set(LIEGRAPH_BLAS_LIBRARY "")
set(LIEGRAPH_BLAS_LINK "")
if(LIEGRAPH_USE_OPENBLAS)
  find_library(LIEGRAPH_OPENBLAS_LIBRARY NAMES libopenblas.so.0 openblas
               DOC "OpenBLAS, linked ahead of Ceres' BLAS")
  if(LIEGRAPH_OPENBLAS_LIBRARY)
    set(LIEGRAPH_BLAS_LIBRARY "${LIEGRAPH_OPENBLAS_LIBRARY}")
    # Nothing in liegraph calls BLAS itself, so --as-needed (the toolchain's
    # default here) would drop the library again.
    set(LIEGRAPH_BLAS_LINK "-Wl,--push-state,--no-as-needed"
        "${LIEGRAPH_BLAS_LIBRARY}" "-Wl,--pop-state")
    message(STATUS "liegraph: CHOLMOD will use ${LIEGRAPH_BLAS_LIBRARY}")
  else()
    message(WARNING "liegraph: OpenBLAS not found (Debian: libopenblas0-serial); "
                    "CHOLMOD will use Ceres' BLAS, which is slower")
  endif()
endif()

if(LIEGRAPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Sources include each other as "liegraph/<folder>/<file>.h", which is also how
# they are installed. In the build tree, include/liegraph points at the
# source root.
set(LIEGRAPH_BUILD_INCLUDE_DIR "${PROJECT_BINARY_DIR}/include")
file(MAKE_DIRECTORY "${LIEGRAPH_BUILD_INCLUDE_DIR}")
if(NOT EXISTS "${LIEGRAPH_BUILD_INCLUDE_DIR}/liegraph")
  file(CREATE_LINK "${PROJECT_SOURCE_DIR}" "${LIEGRAPH_BUILD_INCLUDE_DIR}/liegraph" SYMBOLIC)
endif()

# Where the public benchmark graphs live (read when present, never committed).
set(LIEGRAPH_DATASETS_DIR "${PROJECT_SOURCE_DIR}/../shared/datasets"
    CACHE PATH "Folder with the public benchmark g2o files")

if(LIEGRAPH_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
add_subdirectory(manifold)
add_subdirectory(core)
add_subdirectory(datasets)
add_subdirectory(solver)
if(LIEGRAPH_BUILD_PYTHON AND NOT LIEGRAPH_SANITIZE)
  add_subdirectory(python)
endif()

if(LIEGRAPH_INSTALL)
  include(LieGraphInstall)
endif()

if(LIEGRAPH_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LIEGRAPH_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
