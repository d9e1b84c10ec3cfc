# tools/: what the command-line tools share (the command line on gflags, the
# exit statuses, the JSON summary writer, SIGINT/SIGTERM handling, the heap
# set-up). The tools themselves are thin mains next to the layer they expose:
# datasets/liegraph_generate.cc, solver/liegraph_solve.cc.
add_library(liegraph_command_line STATIC command_line.cc interrupts.cc heap.cc)
target_include_directories(liegraph_command_line PUBLIC $<BUILD_INTERFACE:${LIEGRAPH_BUILD_INCLUDE_DIR}>)
target_link_libraries(liegraph_command_line PUBLIC gflags liegraph::core)
liegraph_warnings(liegraph_command_line)
