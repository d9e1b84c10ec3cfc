# The package as other projects use it: installed (find_package) and from
# the source tree (add_subdirectory). Each builds and runs examples/consumer.
set(python_args "")
if(LIEGRAPH_PYTHON_MODULE)
  set(python_args -DPYTHON=${Python3_EXECUTABLE} -DPYTHON_DIR=${LIEGRAPH_PYTHON_INSTALL_DIR})
endif()
foreach(mode install subdirectory)
  add_test(NAME Install.ConsumerBuildsAndRuns_${mode}
           COMMAND ${CMAKE_COMMAND}
                   -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${mode}
                   -DMODE=${mode} -DCXX_COMPILER=${CMAKE_CXX_COMPILER} ${python_args}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
  set_tests_properties(Install.ConsumerBuildsAndRuns_${mode} PROPERTIES LABELS "install;slow" TIMEOUT 1200
                       RESOURCE_LOCK consumer_build)
endforeach()
