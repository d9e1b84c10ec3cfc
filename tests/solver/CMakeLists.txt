liegraph_test(solver_initialize_test SOURCES initialize_test.cc DEPS liegraph::solver liegraph::datasets)
liegraph_test(solver_metrics_test SOURCES metrics_test.cc DEPS liegraph::solver liegraph::datasets)
liegraph_test(solver_objectives_test SOURCES objectives_test.cc DEPS liegraph::solver liegraph::datasets)
liegraph_test(solver_solve_test SOURCES solve_test.cc DEPS liegraph::solver liegraph::datasets)
liegraph_test(solver_cancel_test SOURCES cancel_test.cc DEPS liegraph::solver liegraph::datasets)
liegraph_test(solver_public_graphs_test SOURCES public_graphs_test.cc DEPS liegraph::solver liegraph::datasets)
if(LIEGRAPH_BUILD_TOOLS)
  foreach(test tool tool_flags tool_interrupt)
    liegraph_test(solver_${test}_test SOURCES ${test}_test.cc DEPS liegraph::datasets)
    target_compile_definitions(solver_${test}_test PRIVATE
        LIEGRAPH_SOLVE_BINARY="$<TARGET_FILE:liegraph_solve>"
        LIEGRAPH_GENERATE_BINARY="$<TARGET_FILE:liegraph_generate>"
        LIEGRAPH_BLAS_LIBRARY="${LIEGRAPH_BLAS_LIBRARY}")
    add_dependencies(solver_${test}_test liegraph_solve liegraph_generate)
  endforeach()
endif()
liegraph_test(solver_linear_solver_choice_test SOURCES linear_solver_choice_test.cc DEPS liegraph::solver liegraph::datasets)
liegraph_test(solver_solve_stages_test SOURCES solve_stages_test.cc DEPS liegraph::solver liegraph::datasets)
liegraph_test(solver_robust_test SOURCES robust_test.cc DEPS liegraph::solver liegraph::datasets)
