# datasets/: pose graphs in and out of files, and made up: g2o reading and
# writing, TUM export, synthetic graphs with ground truth. On the graph core
# (no Ceres). Public headers here; internal/ is not installed.
#
#   g2o.h                          the g2o/TUM API (g2o_read.cc, g2o_write.cc)
#   generate.h/.cc                 synthetic graphs: noise, truth
#   outliers.h/.cc                 wrong closures by policy, misstated information
#   internal/noise.h               tangent noise, random poses, information of sigmas
#   atomic_file.h/.cc              temporary file + rename
#   internal/trajectories.h        the shapes' true paths and loop closures
#   internal/line_reader.h         bounded-memory line reading, text check
#   internal/text_fields.h         line splitting, strict numbers
#   internal/upper_triangle.h      EDGE_SE3:QUAT / EDGE_SE2 information packing
#   internal/graph_equality.h      exact graph comparison (tests, fuzzing)
#   internal/random.h              reproducible uniform/Gaussian/rotations
#   liegraph_generate.cc           the generator tool (gflags)
#   fuzz_g2o.cc                    libFuzzer target for ParseG2o (LIEGRAPH_FUZZ)
set(LIEGRAPH_DATASETS_SOURCES
    atomic_file.cc
    g2o_read.cc
    g2o_write.cc
    generate.cc
    graph_equality.cc
    line_reader.cc
    outliers.cc
    random.cc
    text_fields.cc
    trajectories.cc)
liegraph_library(datasets SOURCES ${LIEGRAPH_DATASETS_SOURCES}
                 DEPS liegraph::core)

if(LIEGRAPH_BUILD_TOOLS)
  add_executable(liegraph_generate liegraph_generate.cc)
  target_link_libraries(liegraph_generate PRIVATE liegraph::datasets liegraph_command_line gflags)
  liegraph_warnings(liegraph_generate)
endif()

# The fuzz target compiles the library sources itself so that all of them
# carry the fuzzer's coverage instrumentation and the sanitizers.
if(LIEGRAPH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LIEGRAPH_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  get_target_property(core_sources liegraph_core SOURCES)
  list(TRANSFORM core_sources PREPEND "${PROJECT_SOURCE_DIR}/core/")
  add_executable(liegraph_fuzz_g2o fuzz_g2o.cc ${LIEGRAPH_DATASETS_SOURCES}
                 ${core_sources})
  target_link_libraries(liegraph_fuzz_g2o PRIVATE liegraph::lie)
  target_compile_options(liegraph_fuzz_g2o PRIVATE
      -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
      -fno-omit-frame-pointer)
  target_link_options(liegraph_fuzz_g2o PRIVATE
      -fsanitize=fuzzer,address,undefined)
  liegraph_warnings(liegraph_fuzz_g2o)
endif()
