# Small helpers shared by the folders' CMakeLists.

# Warnings for liegraph's own code (dependencies come in as SYSTEM includes).
function(liegraph_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

# liegraph_library(NAME SOURCES ... DEPS ...): a library target liegraph_NAME
# with the alias liegraph::NAME, its headers reached as "liegraph/...".
function(liegraph_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(liegraph_${name} ${ARG_SOURCES})
  add_library(liegraph::${name} ALIAS liegraph_${name})
  set_target_properties(liegraph_${name} PROPERTIES EXPORT_NAME ${name}
                        POSITION_INDEPENDENT_CODE ON)
  target_include_directories(liegraph_${name} PUBLIC
      $<BUILD_INTERFACE:${LIEGRAPH_BUILD_INCLUDE_DIR}>
      $<INSTALL_INTERFACE:include>)
  target_link_libraries(liegraph_${name} PUBLIC ${ARG_DEPS})
  target_compile_features(liegraph_${name} PUBLIC cxx_std_17)
  liegraph_warnings(liegraph_${name})
endfunction()

# liegraph_test(NAME SOURCES ... DEPS ...): a GoogleTest binary run by ctest,
# its tests labelled with the layer (the part of NAME before the first "_").
# Every test has a timeout (a hang fails instead of holding CI), and is
# labelled with its layer; SLOW adds the label `slow` (solves of the public
# graphs, tools run many times), so that `ctest -LE slow` is a quick pass.
set(LIEGRAPH_TEST_TIMEOUT 300 CACHE STRING "Seconds a test may run before ctest fails it")
function(liegraph_test name)
  cmake_parse_arguments(ARG "SLOW" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
      LIEGRAPH_DATASETS_DIR="${LIEGRAPH_DATASETS_DIR}"
      LIEGRAPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  liegraph_warnings(${name})
  string(REGEX REPLACE "_.*" "" layer "${name}")
  # One target per layer's tests (liegraph_manifold_tests, …), so that a
  # build of a layer's tests is one parallel build.
  if(NOT TARGET liegraph_${layer}_tests)
    add_custom_target(liegraph_${layer}_tests)
  endif()
  add_dependencies(liegraph_${layer}_tests ${name})
  if(CMAKE_VERSION VERSION_GREATER_EQUAL 3.18)
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${layer} TIMEOUT ${LIEGRAPH_TEST_TIMEOUT})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${layer} TIMEOUT ${LIEGRAPH_TEST_TIMEOUT})
  endif()
  if(ARG_SLOW)
    # gtest_discover_tests flattens a list of labels; both are set by a file
    # ctest reads after the discovered tests.
    set(slow_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_slow.cmake")
    file(WRITE "${slow_file}"
         "foreach(test IN LISTS ${name}_TESTS)\n"
         "  set_tests_properties(\"\${test}\" PROPERTIES LABELS \"${layer};slow\")\n"
         "endforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${slow_file}")
  endif()
endfunction()
