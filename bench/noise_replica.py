#!/usr/bin/env python3
"""How far is a public graph's outlier-free solve from the truth? A
parametric bootstrap: writes bench/robust-public-noise.md.

The public graphs have no ground truth, so the outlier-robustness benchmark
measures every answer against the outlier-free solve (ATE 0 by definition).
This script asks what that reference is itself worth. It takes the
outlier-free solve T* as the truth of a replica world, draws every edge's
measurement afresh as Z = (T*_i⁻¹ T*_j) · E⁻¹, so that g2o's error
Z⁻¹ T*_i⁻¹ T*_j at the truth is E itself, with E's [t; vec(q)] drawn from
N(0, s · Ω⁻¹) (Ω the edge's information, g2o's convention, s a variance
scale). Under liegraph's default objective (se3log, which whitens Log(E)
with the information mapped by ω ≈ 2 vec(q)) that is N(0, s I) to first
order. It solves each replica with liegraph_solve's defaults and reports the
replica solve's ATE against T*. Two scales: s = 1 (the file's
information as stated; skipped when the next is below 0.01, as on
parking-garage, whose information is far weaker than its residuals) and
s = the a-posteriori variance factor of the outlier-free solve,
Σ‖r‖² / (6m − 6(n − 1)) with Σ‖r‖² the se3log objective (twice Ceres' final
cost): the scale the residuals actually have.

If the real graph's noise is like the replica's, the real outlier-free solve
is about as far from the real truth, ATE₀. An answer at ATE d from the
outlier-free solve is then between |ATE₀ − d| and ATE₀ + d from the truth, by
the triangle inequality (liegraph's ATE is the RMS over positions after a
rigid SE(3) fit, no scale, and a rigid motion is an isometry): about
1 + d / ATE₀ times the outlier-free solve's own error or less. That ratio is
an estimate, not a bound: ATE₀ is measured on replicas, not on the real
graph. The report takes the smallest replica's ATE₀ for it.

Usage: /usr/bin/python3 bench/noise_replica.py [--graphs=torus3D,...]
       [--replicas=5] [--deviations=torus3D=0.026,0.018]
"""
import argparse
import datetime
import os
import statistics
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from benchmark import Tools, write_atomically  # noqa: E402


def quaternion_to_matrix(q):
    """[qx qy qz qw] (any norm) to a rotation matrix."""
    x, y, z, w = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def matrix_to_quaternion(R):
    """A rotation matrix to [qx qy qz qw] with qw ≥ 0 (Shepperd's method)."""
    trace = np.trace(R)
    k = int(np.argmax([trace, R[0, 0], R[1, 1], R[2, 2]]))
    if k == 0:
        w = 0.5 * np.sqrt(1 + trace)
        q = np.array([(R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w),
                      (R[1, 0] - R[0, 1]) / (4 * w), w])
    else:
        i, j, l = [(0, 1, 2), (1, 2, 0), (2, 0, 1)][k - 1]
        v = np.zeros(3)
        v[i] = 0.5 * np.sqrt(1 + R[i, i] - R[j, j] - R[l, l])
        v[j] = (R[j, i] + R[i, j]) / (4 * v[i])
        v[l] = (R[l, i] + R[i, l]) / (4 * v[i])
        w = (R[l, j] - R[j, l]) / (4 * v[i])
        q = np.array([v[0], v[1], v[2], w])
    return q if q[3] >= 0 else -q


def read_g2o(path):
    """VERTEX_SE3:QUAT poses {id: (t, R)} and EDGE_SE3:QUAT lines split into
    fields; every other line is kept as it is."""
    vertices, edges, other = {}, [], []
    with open(path) as f:
        for line in f:
            fields = line.split()
            if not fields:
                continue
            if fields[0] == "VERTEX_SE3:QUAT":
                values = [float(v) for v in fields[2:9]]
                vertices[int(fields[1])] = (np.array(values[:3]), quaternion_to_matrix(values[3:]))
            elif fields[0] == "EDGE_SE3:QUAT":
                edges.append(fields)
            else:
                other.append(line.rstrip("\n"))
    return vertices, edges, other


def information(fields):
    upper = [float(v) for v in fields[10:31]]
    omega = np.zeros((6, 6))
    k = 0
    for r in range(6):
        for c in range(r, 6):
            omega[r, c] = omega[c, r] = upper[k]
            k += 1
    return omega


def write_replica(source, covariances, truth, scale, rng, path):
    """source's vertices and edge information, measurements drawn about
    truth; covariances[k] is edge k's Ω⁻¹. Returns how many rotation draws passed a half-turn (|vec q| ≥ 1)
    and were clipped to one."""
    vertices, edges, other = source
    poses = truth[0]
    lines = []
    clipped = 0
    for i, (t, R) in sorted(vertices.items()):
        q = matrix_to_quaternion(R)
        lines.append("VERTEX_SE3:QUAT %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g" % (i, *t, *q))
    for fields, covariance in zip(edges, covariances):
        i, j = int(fields[1]), int(fields[2])
        (ti, Ri), (tj, Rj) = poses[i], poses[j]
        t_true, R_true = Ri.T @ (tj - ti), Ri.T @ Rj
        error = rng.multivariate_normal(np.zeros(6), scale * covariance)
        vec = error[3:]
        norm = np.linalg.norm(vec)
        if norm >= 1:  # a draw past a half-turn: keep its axis, at a half-turn
            vec, norm = vec / norm, 1.0
            clipped += 1
        R_error = quaternion_to_matrix([*vec, np.sqrt(1 - norm * norm)])
        # Z = Z_true · E⁻¹, E = (error[:3], R_error).
        t = t_true - R_true @ R_error.T @ error[:3]
        q = matrix_to_quaternion(R_true @ R_error.T)
        lines.append("EDGE_SE3:QUAT %d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %s"
                     % (i, j, *t, *q, " ".join(fields[10:31])))
    lines += other
    write_atomically(path, "\n".join(lines) + "\n")
    return clipped


def solve(tools, path, extra):
    result = tools.solve(path, extra)
    if "error" in result:
        raise SystemExit(f"noise replica: liegraph_solve --input={path}: {result['error']}")
    return result


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default=os.path.join(root, "build-bench"))
    parser.add_argument("--datasets", default=os.path.join(root, "..", "shared", "datasets"))
    parser.add_argument("--work", default="/tmp/liegraph-noise-replica")
    parser.add_argument("--out", default=os.path.join(root, "bench", "robust-public-noise.md"))
    parser.add_argument("--graphs", default="sphere2500,torus3D,parking-garage")
    parser.add_argument("--replicas", type=int, default=5)
    parser.add_argument("--deviations", default="torus3D=0.026,0.018",
                        help="graph=d1,d2;...: ATEs off the outlier-free solve to bound")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    tools = Tools(args.build, args.work, timeout=None)
    deviations = {}
    for item in filter(None, args.deviations.split(";")):
        graph, _, values = item.partition("=")
        deviations[graph] = [float(v) for v in values.split(",")]
    command = "/usr/bin/python3 bench/noise_replica.py " + " ".join(sys.argv[1:])
    out = ["# How far the public graphs' outlier-free solves are from the truth", "",
           f"Generated by `{command.strip()}` on {datetime.date.today()} (bench/noise_replica.py's "
           "docstring says what it does). Replica worlds: the outlier-free solve is the truth, every "
           "measurement is drawn afresh from the edge's information times a variance scale s, and the "
           f"replica is solved with liegraph_solve's defaults; {args.replicas} replicas per row, ATE "
           "(after rigid alignment) of the replica's solve against that truth.", "",
           "The replicas' own Σ‖r‖² / redundancy should come out near s: it checks the draw.", "",
           "| graph | Σ‖r‖² / redundancy of the outlier-free solve | scale s | replicas' Σ‖r‖² / redundancy "
           "(median) | ATE₀ median | ATE₀ range | rotation draws clipped at a half-turn |",
           "|---|---:|---:|---:|---:|---:|---:|"]
    bounds, notes = [], []
    for graph_index, graph in enumerate(args.graphs.split(",")):
        source_path = os.path.join(args.datasets, graph + ".g2o")
        if not os.path.exists(source_path):
            print(f"noise replica: {source_path} not found, skipping {graph}", file=sys.stderr)
            continue
        solved = os.path.join(args.work, graph + "_solved.g2o")
        summary = solve(tools, source_path, [f"--output={solved}"])
        source, truth = read_g2o(source_path), read_g2o(solved)
        n, m = len(source[0]), len(source[1])
        missing = {int(f[k]) for f in source[1] for k in (1, 2)} - set(source[0])
        if missing or any(line.split()[0] == "FIX" for line in source[2] if line.split()):
            raise SystemExit(f"noise replica: {source_path}: needs a VERTEX_SE3:QUAT line for every "
                             "edge's vertex and no FIX lines (the redundancy counts n − 1 free poses)")
        factor = 2 * summary["final_cost"] / (6 * m - 6 * (n - 1))
        informations = [information(f) for f in source[1]]
        covariances = [np.linalg.inv(omega) for omega in informations]
        eigenvalues = np.array([np.linalg.eigvalsh(omega) for omega in informations])
        singular = int((eigenvalues[:, 0] < 1e-3 * eigenvalues[:, -1]).sum())
        if singular:
            notes.append(f"{graph}: {singular} of its {m} edges have an information whose smallest eigenvalue "
                         f"is below 1e-3 of its largest (down to {eigenvalues[:, 0].min():.3g}); the draw along "
                         "that direction is huge, and where it is a rotation it can pass a half-turn and be "
                         "clipped. Those edges carry next to no weight along it, in the replica as in the file.")
        scales = (1.0, factor)
        if factor < 0.01:  # parking-garage: draws at s = 1 would often pass a half-turn
            out.append(f"| {graph} | {factor:.3g} | 1 | not drawn: the residuals scatter "
                       f"{1 / factor:.3g}× less than the file's covariance says | | | |")
            scales = (factor,)
        for scale_index, scale in enumerate(scales):
            ates, factors, clipped = [], [], 0
            for replica in range(1, args.replicas + 1):
                rng = np.random.default_rng([replica, graph_index, scale_index])
                path = os.path.join(args.work, f"{graph}-scale{scale_index}-r{replica}.g2o")
                clipped += write_replica(source, covariances, truth, scale, rng, path)
                result = solve(tools, path, [f"--ground_truth={solved}"])
                ates.append(result["ate_rmse_m"])
                factors.append(2 * result["final_cost"] / (6 * m - 6 * (n - 1)))
                print(f"noise replica: {graph} s={scale:.3g} replica {replica}: ATE {ates[-1]:.4g} m",
                      file=sys.stderr)
            median, low, high = statistics.median(ates), min(ates), max(ates)
            out.append(f"| {graph} | {factor:.3g} | {scale:.4g} | {statistics.median(factors):.3g} | "
                       f"{median:.3g} m | {low:.3g}–{high:.3g} m | {clipped} |")
            for d in deviations.get(graph, []):
                bounds.append(f"| {graph} | {d:g} m | {scale:.4g} | {abs(low - d):.3g}–{high + d:.3g} m | "
                              f"≈ {1 + d / low:.3f}× |")
    out += [""] + notes if notes else []
    if bounds:
        out += ["", "An answer d from the outlier-free solve is between |ATE₀ − d| and ATE₀ + d from the truth "
                "(triangle inequality; over the replicas' range of ATE₀), so about 1 + d / ATE₀ times the "
                "outlier-free solve's own error or less (an estimate, from the smallest replica ATE₀: the real "
                "graph's ATE₀ is not known):", "",
                "| graph | d | scale s | distance from the truth | ratio to the outlier-free solve's |",
                "|---|---:|---:|---:|---:|"] + bounds
    write_atomically(args.out, "\n".join(out) + "\n")
    print(f"noise replica: wrote {args.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
