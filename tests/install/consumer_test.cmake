# Installs liegraph into a fresh prefix, moves the prefix elsewhere (the
# package must be relocatable), then configures, builds and runs the
# out-of-tree consumer in examples/consumer against it. With
# -DMODE=subdirectory it builds the consumer from the source tree instead.
# With PYTHON and PYTHON_DIR (the Python module is built), the installed
# package must import from <prefix>/PYTHON_DIR and solve.
# Arguments: BUILD_DIR SOURCE_DIR WORK_DIR MODE [CXX_COMPILER] [PYTHON PYTHON_DIR]
cmake_minimum_required(VERSION 3.16)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "failed (${result}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(consumer_args -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX_COMPILER})

if(MODE STREQUAL "install")
  run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/staging")
  file(RENAME "${WORK_DIR}/staging" "${WORK_DIR}/prefix")
  set(prefix "${WORK_DIR}/prefix")
  foreach(expected include/liegraph/manifold/se3.h include/liegraph/solver/solve.h
                   include/liegraph/core/pose_graph_builder.h
                   include/liegraph/datasets/g2o.h bin/liegraph_solve bin/liegraph_generate)
    if(NOT EXISTS "${prefix}/${expected}")
      message(FATAL_ERROR "not installed: ${expected}")
    endif()
  endforeach()
  # The installed headers are the public API: no internals.
  file(GLOB_RECURSE internal_headers "${prefix}/include/liegraph/*/internal/*")
  if(internal_headers)
    message(FATAL_ERROR "internal headers installed: ${internal_headers}")
  endif()
  file(GLOB_RECURSE config_files "${prefix}/*/cmake/LieGraph/*.cmake")
  if(NOT config_files)
    message(FATAL_ERROR "no LieGraphConfig.cmake under ${prefix}")
  endif()
  foreach(file ${config_files})
    file(READ "${file}" text)
    foreach(forbidden "${BUILD_DIR}" "${SOURCE_DIR}" "${WORK_DIR}")
      string(FIND "${text}" "${forbidden}" at)
      if(NOT at EQUAL -1)
        message(FATAL_ERROR "${file} names the absolute path ${forbidden}: not relocatable")
      endif()
    endforeach()
  endforeach()
  if(PYTHON)
    run(${CMAKE_COMMAND} -E env "PYTHONPATH=${prefix}/${PYTHON_DIR}" ${PYTHON} -c
        "import liegraph\ng, t = liegraph.generate(poses=100)\nprint(liegraph.__file__, liegraph.solve(g).termination)")
    message(STATUS "python: ${last_output}")
    if(NOT last_output MATCHES "${prefix}/.*CONVERGENCE")
      message(FATAL_ERROR "the installed Python package did not solve: ${last_output}")
    endif()
  endif()
  list(APPEND consumer_args "-DCMAKE_PREFIX_PATH=${prefix}")
else()
  list(APPEND consumer_args "-DLIEGRAPH_SOURCE_DIR=${SOURCE_DIR}")
endif()

run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/consumer" -B "${WORK_DIR}/consumer" ${consumer_args})
run(${CMAKE_COMMAND} --build "${WORK_DIR}/consumer" -j2)
run("${WORK_DIR}/consumer/square_loop")
message(STATUS "square_loop: ${last_output}")
if(NOT last_output MATCHES "CONVERGENCE")
  message(FATAL_ERROR "the consumer did not converge: ${last_output}")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
