# solver/: estimating the poses of a graph with Ceres, on the graph core and
# the Lie groups (not on datasets/): objectives (residuals with analytic and
# autodiff Jacobians), pose parametrizations, initialisation, metrics, the
# choice of linear solver, and Solve(), the one place a ceres::Problem is
# built. Public headers here; internal/ is not installed:
#
#   internal/solve_stages.h        the stages Solve() chains
#   internal/edge_costs.h          the analytic cost-function classes
#   internal/residuals.h           the templated residuals (autodiff twins)
#   internal/planar_residuals.h    the same for planar graphs (planar.h:
#                                  planar_costs.cc, planar_solve.cc)
#   internal/openmp_thread_cap.h   SuiteSparse's OpenMP threads
#   internal/blas.h                which BLAS the factorisation calls
#   internal/damped_newton.h       Newton's damped loop, for the chordal
#                                  objective at rank d (chordal_newton.cc)
#                                  and the staircase's ranks (staircase.cc)
#   internal/certified_solve.h     SolveOptions::certify: certificate,
#                                  polish, staircase
#   internal/consistent_groups.h   held-out edges that agree, for GNC's
#                                  group readmission
#   liegraph_solve.cc              the solve tool (gflags, glog, datasets)
#   liegraph_solve_output.cc       its progress lines, summaries and outputs
#                                  (internal/liegraph_solve_output.h)
#   progress_printer.cc            its progress on stderr, phase by phase
#                                  (internal/progress_printer.h)
#
# It links the serial OpenBLAS ahead of Ceres' BLAS (see the top-level
# CMakeLists.txt).
liegraph_library(solver
  SOURCES initialize.cc metrics.cc objectives.cc analytic_costs.cc autodiff_costs.cc
          parametrization.cc robust.cc consistent_groups.cc solve.cc solve_stages.cc gnc_stage.cc noise_scale.cc tree_innovations.cc openmp_thread_cap.cc blas.cc
          linear_solver_choice.cc planar_costs.cc planar_solve.cc
          certificate.cc certificate_matrices.cc chordal_newton.cc staircase.cc jacobi_cg.cc
  DEPS ${LIEGRAPH_BLAS_LINK} liegraph::manifolds liegraph::core Ceres::ceres
       ${CMAKE_DL_LIBS})
# The chordal initialisation factors its large systems with CHOLMOD directly
# (Eigen's CholmodSupport), the SuiteSparse library Ceres is built with.
target_link_libraries(liegraph_solver PRIVATE SuiteSparse::CHOLMOD)
# The certificate's eigenvalue search when it fails: Spectra's shift-and-invert
# Lanczos (header-only, Debian's libspectra-dev; its headers are needed only to
# build liegraph, not by projects that link it).
target_link_libraries(liegraph_solver PRIVATE $<BUILD_INTERFACE:Spectra::Spectra>)

# The solve's summary fields, JSON and outputs (internal/liegraph_solve_output.h),
# shared by liegraph_solve and the Python module (python/), not installed.
if(LIEGRAPH_BUILD_TOOLS OR LIEGRAPH_BUILD_PYTHON)
  add_library(liegraph_solve_report STATIC liegraph_solve_output.cc)
  set_target_properties(liegraph_solve_report PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(liegraph_solve_report PUBLIC liegraph::solver liegraph::datasets)
  liegraph_warnings(liegraph_solve_report)
endif()
if(LIEGRAPH_BUILD_TOOLS)
  add_executable(liegraph_solve liegraph_solve.cc progress_printer.cc)
  target_link_libraries(liegraph_solve PRIVATE liegraph_solve_report
                        liegraph_command_line gflags glog::glog)
  liegraph_warnings(liegraph_solve)
endif()
