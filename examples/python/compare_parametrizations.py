#!/usr/bin/env python3
"""Compares liegraph's pose parametrizations on one generated graph: the same
objective from the same (odometry) start, convergence per parametrization and
the solved trajectory against the ground truth.

  PYTHONPATH=build/python /usr/bin/python3 \
      examples/python/compare_parametrizations.py [out.png]
"""
import sys

import matplotlib
if len(sys.argv) > 1:
    matplotlib.use("Agg")
import matplotlib.pyplot as plt

import liegraph

graph, truth = liegraph.generate(shape="sphere", poses=1000, seed=1,
                                 rotation_sigma=0.02, translation_sigma=0.1)
figure, (convergence, trajectory) = plt.subplots(1, 2, figsize=(11, 4.5))
for parametrization in ("se3", "se3_left", "so3xr3", "quaternion"):
    for jacobians in ("analytic", "autodiff"):
        report = liegraph.solve(graph, objective="g2o", init="odometry",
                                parametrization=parametrization,
                                jacobians=jacobians, ground_truth=truth)
        print(f"{parametrization:10} {jacobians:8} {report.iterations:3} it. "
              f"{report.solve_seconds:6.3f} s  chi2 {report.g2o_chi2_final:.6f}"
              f"  ATE {report.ate_rmse_m:.4f} m")
        # trace columns: iteration, cost, |gradient|, |step|, seconds, ok
        convergence.semilogy(report.trace[:, 4], report.trace[:, 1], ".-",
                             label=f"{parametrization}, {jacobians}")

convergence.set(xlabel="solve time [s]", ylabel="cost (1/2 chi2)",
                title="Levenberg-Marquardt from the odometry start")
convergence.legend(fontsize=8)
trajectory.plot(truth.poses[:, 0], truth.poses[:, 1], "k-", lw=0.6,
                label="ground truth")
trajectory.plot(report.initial_poses[:, 0], report.initial_poses[:, 1],
                "r-", lw=0.4, alpha=0.5, label="odometry start")
aligned = report.graph.poses  # liegraph fixes vertex 0 at its true pose
trajectory.plot(aligned[:, 0], aligned[:, 1], "b.", ms=1.5, label="solved")
trajectory.set(xlabel="x [m]", ylabel="y [m]", aspect="equal",
               title="trajectory (top view)")
trajectory.legend(fontsize=8)
figure.tight_layout()
if len(sys.argv) > 1:
    figure.savefig(sys.argv[1], dpi=120)
else:
    plt.show()
