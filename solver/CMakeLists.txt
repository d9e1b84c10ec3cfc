# solver/: objectives (residuals with analytic and autodiff Jacobians),
# initialisation, metrics, the choice of linear solver, and Solve(): the one
# place a ceres::Problem is built. It links the serial OpenBLAS ahead of
# Ceres' BLAS (see the top-level CMakeLists.txt).
liegraph_library(solver
  SOURCES initialize.cc metrics.cc objectives.cc analytic_costs.cc autodiff_costs.cc solve.cc
          blas.cc linear_solver_choice.cc
  DEPS ${LIEGRAPH_BLAS_LINK} liegraph::manifolds liegraph::datasets Ceres::ceres
       ${CMAKE_DL_LIBS})

if(LIEGRAPH_BUILD_TOOLS)
  add_executable(liegraph_solve liegraph_solve.cc)
  target_link_libraries(liegraph_solve PRIVATE liegraph::solver liegraph_command_line gflags glog::glog)
  liegraph_warnings(liegraph_solve)
endif()
