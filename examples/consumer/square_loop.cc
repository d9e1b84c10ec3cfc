// Builds a small pose graph in code — a robot driving three laps of a
// square, with noisy odometry and a loop closure at every corner — solves it
// with liegraph and prints how far the result is from the truth.
#include <cmath>
#include <cstdio>
#include <random>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/solver/solve.h"

int main() {
  using liegraph::SE3d;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);

  // The truth: 4 poses per lap, each a 1 m step then a 90° turn about z.
  liegraph::Vector6d step;
  step << 1.0, 0.0, 0.0, 0.0, 0.0, M_PI / 2;
  const int laps = 3, per_lap = 4, n = laps * per_lap;
  std::vector<SE3d> true_poses = {SE3d()};
  while (static_cast<int>(true_poses.size()) < n)
    true_poses.push_back(true_poses.back() * liegraph::se3::Exp(step));

  // The graph to solve: every vertex at the identity (the solver
  // initialises itself), noisy measurements Z_ij = g_i⁻¹ g_j Exp(noise),
  // information over [t; vec(q)]. The truth: the same vertices where they
  // really are.
  liegraph::PoseGraphBuilder builder("square"), truth_builder("truth");
  for (int k = 0; k < n; ++k) {
    builder.AddVertex(k, SE3d());
    truth_builder.AddVertex(k, true_poses[k]);
  }
  liegraph::Matrix6d information = liegraph::Matrix6d::Zero();
  information.diagonal() << 2500, 2500, 2500, 10000, 10000, 10000;
  auto add_edge = [&](int i, int j) {
    liegraph::Vector6d xi;
    for (int k = 0; k < 6; ++k) xi(k) = noise(rng);
    builder.AddEdge(
        i, j, true_poses[i].Inverse() * true_poses[j] * liegraph::se3::Exp(xi),
        information);
  };
  for (int k = 1; k < n; ++k) add_edge(k - 1, k);  // odometry
  for (int k = per_lap; k < n; ++k)
    add_edge(k - per_lap, k);  // the same corner, one lap later
  liegraph::PoseGraph graph, truth;
  liegraph::Status status = builder.Build(&graph);
  if (status.ok()) status = truth_builder.Build(&truth);

  // se3log objective, se3 manifold, chordal initialisation.
  const liegraph::SolveOptions options;
  liegraph::SolveReport report;
  if (status.ok()) status = liegraph::Solve(graph, options, &report);
  liegraph::TrajectoryErrors errors;
  if (status.ok())
    status = liegraph::CompareToGroundTruth(graph.WithPoses(report.poses),
                                            truth, &errors);
  if (!status.ok()) {
    std::fprintf(stderr, "%s\n", status.message().c_str());
    return 2;
  }
  std::printf(
      "%s after %d iterations: cost %.6g -> %.6g, ATE %.4f m, rotation %.3f "
      "deg\n",
      report.termination.c_str(), report.iterations, report.initial_cost,
      report.final_cost, errors.ate_rmse_m, errors.rotation_rmse_deg);
  return report.usable ? 0 : 1;
}
