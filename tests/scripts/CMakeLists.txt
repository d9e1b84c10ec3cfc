# The scripts users run on their own files (scripts/plot-graph.py,
# scripts/view-graph.py), driven as a user drives them, with the two tools to
# make and read their inputs.
liegraph_test(scripts_plot_graph_test SOURCES plot_graph_test.cc DEPS liegraph::datasets)
target_compile_definitions(scripts_plot_graph_test PRIVATE
    LIEGRAPH_SOLVE_BINARY="$<TARGET_FILE:liegraph_solve>"
    LIEGRAPH_GENERATE_BINARY="$<TARGET_FILE:liegraph_generate>"
    LIEGRAPH_PLOT_GRAPH_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot-graph.py")
add_dependencies(scripts_plot_graph_test liegraph_solve liegraph_generate)

# view-graph.py is liegraph.view() on the command line: it needs the Python
# module (its browser test is python/tests/test_view_browser.py).
if(LIEGRAPH_PYTHON_MODULE)
  liegraph_test(scripts_view_graph_test SLOW SOURCES view_graph_test.cc DEPS liegraph::datasets)
  target_compile_definitions(scripts_view_graph_test PRIVATE
      LIEGRAPH_SOLVE_BINARY="$<TARGET_FILE:liegraph_solve>"
      LIEGRAPH_GENERATE_BINARY="$<TARGET_FILE:liegraph_generate>"
      LIEGRAPH_VIEW_GRAPH_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/view-graph.py"
      LIEGRAPH_PYTHON_DIR="${PROJECT_BINARY_DIR}/python")
  add_dependencies(scripts_view_graph_test liegraph_solve liegraph_generate liegraph_python)
else()
  message(STATUS "liegraph: no test of scripts/view-graph.py (it needs the Python module)")
endif()
