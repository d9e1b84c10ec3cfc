# The scripts users run on their own files (scripts/plot-graph.py), driven as
# a user drives them, with the two tools to make and read their inputs.
liegraph_test(scripts_plot_graph_test SOURCES plot_graph_test.cc DEPS liegraph::datasets)
target_compile_definitions(scripts_plot_graph_test PRIVATE
    LIEGRAPH_SOLVE_BINARY="$<TARGET_FILE:liegraph_solve>"
    LIEGRAPH_GENERATE_BINARY="$<TARGET_FILE:liegraph_generate>"
    LIEGRAPH_PLOT_GRAPH_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot-graph.py")
add_dependencies(scripts_plot_graph_test liegraph_solve liegraph_generate)
