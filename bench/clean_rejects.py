#!/usr/bin/env python3
"""Which right closures does gnc_tls reject on a generated graph without
wrong ones, and are they the ones the threshold's quantile counts? Writes
bench/robust-clean.md.

The robust target asks that on outlier-free generated graphs gnc_tls reject
no more right closures than the inlier threshold's quantile predicts: with
the default 0.9999 quantile of χ²₆, one closure in 10 000 has drawn noise
past it. A generated graph knows its noise. liegraph_generate draws each
measurement as Z = Z_true · Exp(ξ), ξ = [v; ω] ~ N(0, diag(σ_t² I, σ_r² I)),
and writes the information of g2o's convention (1/σ_t² on t, 4/σ_r² on
vec(q) ≈ ω/2). So ξ = Log(Z_true⁻¹ Z) with Z_true = T_i⁻¹ T_j from the
ground truth, and its whitened square ξ_v²/σ_t² + ξ_ω²/σ_r² is exactly
χ²₆-distributed: the closures whose drawn noise is past the threshold are
known. This script makes the benchmark's outlier-free graphs (bench/robust.md's
gen-sphere, gen-torus and gen-grid, the same liegraph_generate commands),
solves each with liegraph_solve --robust=gnc_tls (the defaults), and sets
the closures it rejects beside those whose noise is past the threshold. For
each graph with a rejection it also solves plainly and reports how much
letting the rejected closures in raises the least-squares optimum (their
innovation): the statistic that TLS compares with the threshold.

Usage: /usr/bin/python3 bench/clean_rejects.py [--seeds=10]
"""
import argparse
import datetime
import math
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from benchmark import Tools, write_atomically  # noqa: E402
from noise_replica import information, quaternion_to_matrix, read_g2o  # noqa: E402
from robust_benchmark import GENERATED  # noqa: E402


def so3_log(R):
    """The rotation vector of R (angles well below π: noise draws)."""
    cos_angle = max(-1.0, min(1.0, 0.5 * (np.trace(R) - 1)))
    angle = math.acos(cos_angle)
    skew = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    scale = 0.5 + angle * angle / 12 if angle < 1e-4 else angle / (2 * math.sin(angle))
    return scale * skew


def se3_log(t, R):
    """[v; ω] with Exp([v; ω]) = (t, R): v = V(ω)⁻¹ t."""
    omega = so3_log(R)
    angle = np.linalg.norm(omega)
    W = np.array([[0, -omega[2], omega[1]], [omega[2], 0, -omega[0]], [-omega[1], omega[0], 0]])
    if angle < 1e-4:
        a, b = 0.5 - angle**2 / 24, 1 / 6 - angle**2 / 120
    else:
        a, b = (1 - math.cos(angle)) / angle**2, (angle - math.sin(angle)) / angle**3
    V = np.eye(3) + a * W + b * W @ W
    return np.concatenate([np.linalg.solve(V, t), omega])


def measurements(graph):
    """[((i, j), t, R, weights)] for each edge of a read_g2o graph: the
    measurement and the whitening of [v; ω], the information's diagonal
    mapped by ω ≈ 2 vec(q) (the generator's information is diagonal)."""
    out = []
    for fields in graph[1]:
        values = [float(v) for v in fields[3:10]]
        omega = information(fields)
        weights = np.concatenate([np.diag(omega)[:3], np.diag(omega)[3:] / 4])
        out.append(((int(fields[1]), int(fields[2])), np.array(values[:3]), quaternion_to_matrix(values[3:]),
                    weights))
    return out


def whitened_squares(edges, poses, closures_only):
    """{(i, j): ξᵀΣ⁻¹ξ} with ξ = Log(Z⁻¹ T_i⁻¹ T_j) for each edge (with poses
    the truth, minus the drawn noise; with a solution, liegraph's se3log
    residual)."""
    out = {}
    for (i, j), t_meas, R_meas, weights in edges:
        if closures_only and abs(i - j) == 1:
            continue
        (ti, Ri), (tj, Rj) = poses[i], poses[j]
        t_pose, R_pose = Ri.T @ (tj - ti), Ri.T @ Rj
        xi = se3_log(R_meas.T @ (t_pose - t_meas), R_meas.T @ R_pose)
        out[(i, j)] = float(np.sum(weights * xi * xi))
    return out


def solved_squares(tools, edges, path, flags, name):
    """liegraph_solve's solution of path with flags, and its whitened squared
    residuals, checked against the solver's own cost."""
    output = path[:-len(".g2o")] + f"_{name}.g2o"
    result = tools.solve(path, flags + [f"--output={output}"])
    if "error" in result:
        raise SystemExit(f"clean rejects: liegraph_solve --input={path}: {result['error']}")
    squares = whitened_squares(edges, read_g2o(output)[0], closures_only=False)
    rejected = {(int(row[0]), int(row[1])) for row in result.get("outlier_edges", [])}
    total = sum(v for edge, v in squares.items() if edge not in rejected)
    if abs(total - 2 * result["final_cost"]) > 1e-6 * total:
        raise SystemExit(f"clean rejects: {path}: Σ‖r‖² {total} here, {2 * result['final_cost']} by liegraph_solve")
    return result, rejected, squares


def poisson_tail(mean, k):
    """P(N ≥ k) for N ~ Poisson(mean)."""
    return 1 - sum(math.exp(-mean) * mean**n / math.factorial(n) for n in range(k))


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default=os.path.join(root, "build-bench"))
    parser.add_argument("--work", default="/tmp/liegraph-clean-rejects")
    parser.add_argument("--out", default=os.path.join(root, "bench", "robust-clean.md"))
    parser.add_argument("--seeds", type=int, default=10)
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    tools = Tools(args.build, args.work, timeout=None)
    rows, details, tests = [], [], []
    noise_sum = 0.0
    totals = {"closures": 0, "expected": 0.0, "drawn": 0, "rejected": 0, "both": 0}
    for name, flags in GENERATED.items():
        counts = {"closures": 0, "expected": 0.0, "drawn": 0, "rejected": 0, "both": 0}
        for seed in range(1, args.seeds + 1):
            path = os.path.join(args.work, f"{name}-s{seed}.g2o")
            truth_path = os.path.join(args.work, f"{name}-s{seed}_truth.g2o")
            subprocess.run([tools.generate_bin, f"--output={path}", f"--ground_truth={truth_path}",
                            f"--seed={seed}", "--outlier_ratio=0"] + flags, check=True, stdout=subprocess.DEVNULL)
            edges = measurements(read_g2o(path))
            result, rejected, gnc = solved_squares(tools, edges, path, ["--robust=gnc_tls"], "gnc_tls")
            threshold, quantile = result["inlier_threshold_squared"], result["inlier_threshold"]
            chi2 = whitened_squares(edges, read_g2o(truth_path)[0], closures_only=True)
            drawn = {edge for edge, value in chi2.items() if value > threshold}
            counts["closures"] += len(chi2)
            counts["expected"] += len(chi2) * (1 - quantile)
            counts["drawn"] += len(drawn)
            counts["rejected"] += len(rejected)
            counts["both"] += len(rejected & drawn)
            noise_sum += sum(chi2.values())
            for edge in sorted(rejected | drawn):
                details.append(f"| {name} | {seed} | {edge[0]}–{edge[1]} | {chi2[edge]:.2f} | "
                               f"{'yes' if edge in drawn else 'no'} | {'yes' if edge in rejected else 'no'} |")
            if rejected:
                _, _, plain = solved_squares(tools, edges, path, [], "plain")
                # The least-squares cost with the rejected closures in (the
                # plain solve) less the cost without them (gnc_tls' solve).
                left_out = sum(plain.values()) - sum(v for e, v in gnc.items() if e not in rejected)
                truncated = [sum(v if abs(e[0] - e[1]) == 1 else min(v, threshold) for e, v in squares.items())
                             for squares in (plain, gnc)]
                tests.append(f"| {name} | {seed} | {len(rejected)} | "
                             f"{', '.join(f'{plain[e]:.2f} / {gnc[e]:.2f}' for e in sorted(rejected))} | "
                             f"{left_out:.2f} | {truncated[0]:.2f} | {truncated[1]:.2f} |")
        rows.append((name, counts))
        for key in totals:
            totals[key] += counts[key]
    rows.append(("all", totals))
    command = "/usr/bin/python3 bench/clean_rejects.py " + " ".join(sys.argv[1:])
    out = ["# Right closures rejected on outlier-free generated graphs", "",
           f"Generated by `{command.strip()}` on {datetime.date.today()} (its docstring says what it "
           f"does); {args.seeds} seeds per graph, liegraph_solve --robust=gnc_tls with its defaults "
           f"(threshold: the {quantile} quantile of χ²₆, c̄² = {threshold:.2f}).", "",
           "Drawn past the threshold: closures whose generated noise ξ has ξᵀΣ⁻¹ξ > c̄² (computed from the "
           "ground truth). Expected: closures × (1 − quantile), the mean of that count.", "",
           "| graph | closures | expected past the threshold | drawn past it | rejected by gnc_tls | "
           "rejected and drawn past it |",
           "|---|---:|---:|---:|---:|---:|"]
    for name, c in rows:
        out.append(f"| {name} | {c['closures']} | {c['expected']:.2f} | {c['drawn']} | {c['rejected']} | "
                   f"{c['both']} |")
    out += ["", f"The drawn noise's mean ξᵀΣ⁻¹ξ over the {totals['closures']} closures is "
            f"{noise_sum / totals['closures']:.3f} (χ²₆'s mean is 6: a check of the computation). "
            f"P(N ≥ {totals['rejected']}) for N ~ Poisson({totals['expected']:.2f}), the count the quantile "
            f"predicts: {poisson_tail(totals['expected'], totals['rejected']):.2f}. (liegraph_generate draws "
            "every shape's noise from one stream per seed, so the same seed's graphs share draws, as the "
            "equal values below show.)", "",
            "Every closure rejected or drawn past the threshold:", "",
            "| graph | seed | edge | ξᵀΣ⁻¹ξ of its drawn noise | past the threshold | rejected |",
            "|---|---:|---|---:|---|---|"] + details
    out += ["", "The closures rejected are not those drawn past the threshold, and need not be: TLS rejects "
            "an edge when the truncated cost Σ min(r², c̄²) (trusted odometry untruncated) is lower without it, "
            "that is when letting it in raises the least-squares optimum by more than c̄². That rise is the "
            "edge's innovation r_pᵀS⁻¹r_p (r_p its residual at the solve without it, S its covariance there, "
            "the measurement's and the prediction's), χ²₆ under the model to first order like the drawn noise, "
            "but a different draw: the solve absorbs part of the noise and the rest of the graph's fit adds to "
            "it. Each graph with a rejection, solved plainly and by gnc_tls:", "",
            "| graph | seed | rejected | its r² at the plain solve / at gnc_tls' | least-squares cost with it "
            "in − without (innovation) | truncated cost at the plain solve | at gnc_tls' |",
            "|---|---:|---:|---|---:|---:|---:|"] + tests
    write_atomically(args.out, "\n".join(out) + "\n")
    print(f"clean rejects: wrote {args.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
