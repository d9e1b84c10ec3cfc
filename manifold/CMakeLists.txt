# manifold/: the SO(3)/SE(3) Lie-group core in exponential coordinates
# (header-only, templated on the scalar, Eigen only: liegraph::lie) and the
# ceres::Manifold adapters on it and the Stiefel manifold St(d, r) of the
# Riemannian staircase (liegraph::manifolds, needs Ceres).
add_library(liegraph_lie INTERFACE)
add_library(liegraph::lie ALIAS liegraph_lie)
set_target_properties(liegraph_lie PROPERTIES EXPORT_NAME lie)
target_include_directories(liegraph_lie INTERFACE
    $<BUILD_INTERFACE:${LIEGRAPH_BUILD_INCLUDE_DIR}>
    $<INSTALL_INTERFACE:include>)
target_link_libraries(liegraph_lie INTERFACE Eigen3::Eigen)
target_compile_features(liegraph_lie INTERFACE cxx_std_17)

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/ceres_manifolds.cc")
  liegraph_library(manifolds SOURCES ceres_manifolds.cc stiefel.cc DEPS liegraph::lie Ceres::ceres)
endif()
