#!/usr/bin/env python3
"""liegraph planar benchmark: the public planar graphs (intel, MIT, CSAIL,
manhattan, city10000, kitti_00) and generated planar worlds, solved by
liegraph_solve; writes bench/planar.md.

Sections:
  optimum   --objective=chordal from the chordal start against SE-Sync's
            certified optimum f* (../shared/datasets/README.md)
  matrix    objective (se2log, g2o) x parametrization (se2, se2_left,
            angle_r2) x jacobians x init, wall-time ratios to the Ceres
            pose_graph_2d configuration measured in the same run
  robust    generated worlds with wrong loop closures: ATE against the
            outlier-free solve, precision and recall, by GNC start
  basin     how often each start reaches the minimum next to the truth as
            the rotation noise of a generated manhattan world grows

Every cell is the median wall time (the whole process) of --runs runs.
Reuses bench/benchmark.py's runner (Tools, cell).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchmark as B  # noqa: E402

PUBLIC = ["intel", "MIT", "CSAIL", "manhattan", "city10000", "kitti_00"]
# SE-Sync's certified optima and its single-threaded times on this machine
# class (../shared/datasets/README.md).
OPTIMA = {"intel": 52.34823, "MIT": 61.15412, "CSAIL": 31.70372, "manhattan": 6431.391,
          "city10000": 638.6246, "kitti_00": 125.6982}
SESYNC_SECONDS = {"intel": 0.22, "MIT": 0.11, "CSAIL": 0.13, "manhattan": 0.48,
                  "city10000": 2.3, "kitti_00": 0.48}
OBJECTIVES = ["g2o", "se2log"]
PARAMETRIZATIONS = ["se2", "se2_left", "angle_r2"]
JACOBIANS = ["analytic", "autodiff"]
# Ceres' pose_graph_2d example: [x y θ] as R² and a normalised angle,
# automatic differentiation, g2o's EdgeSE2-like error, the file's poses,
# Ceres' default trust region. Edge-only files have no poses: it starts
# from the odometry there.
BASELINE = {"objective": "g2o", "parametrization": "angle_r2", "jacobians": "autodiff"}
BASELINE_EXTRA = ["--initial_trust_region_radius=1e4"]
DEFAULT = {"objective": "g2o", "parametrization": "se2", "jacobians": "analytic", "init": "chordal"}
GENERATED = {"gen-manhattan": ["--shape=manhattan", "--seed=1"],
             "gen-city": ["--shape=city", "--seed=1"]}
SAME = 1e-6


def has_vertices(path):
    with open(path, errors="replace") as f:
        return any(line.startswith("VERTEX_SE2") for line in f)


def graphs(args, tools):
    out = []
    for name in PUBLIC:
        path = os.path.join(args.datasets, name + ".g2o")
        if os.path.exists(path):
            out.append((name, path, None))
        else:
            B.log(f"planar benchmark: {path} is absent: skipped")
    for name, flags in GENERATED.items():
        graph, truth = tools.generate(name, flags)
        out.append((name, graph, truth))
    return out


def flags_of(objective, parametrization, jacobians, init):
    return [f"--objective={objective}", f"--parametrization={parametrization}",
            f"--jacobians={jacobians}", f"--init={init}"]


def baseline_init(path):
    return "file" if has_vertices(path) else "odometry"


def run_optimum(tools, datasets, args):
    out = []
    for name, path, _ in datasets:
        if name not in OPTIMA:
            continue
        r = B.cell(tools, path, ["--objective=chordal"], args.runs, args.cell_budget)
        out.append(dict(B.slim(r), dataset=name))
        B.log(f"optimum {name}: {r.get('error') or r['chordal_final']}")
    return out


def run_matrix(tools, datasets, args):
    out = []
    for name, path, truth in datasets:
        inits = [baseline_init(path), "chordal"]
        for objective in OBJECTIVES:
            for p in PARAMETRIZATIONS:
                for j in JACOBIANS:
                    for init in inits:
                        flags = flags_of(objective, p, j, init)
                        baseline = (objective, p, j) == tuple(BASELINE.values()) and init == inits[0]
                        if baseline:
                            flags += BASELINE_EXTRA
                        if truth:
                            flags.append(f"--ground_truth={truth}")
                        r = B.cell(tools, path, flags, args.runs, args.cell_budget)
                        row = dict(B.slim(r), dataset=name, objective=objective, parametrization=p,
                                   jacobians=j, init=init, baseline=baseline)
                        out.append(row)
                        status = r.get("error") or f"{r['wall']:.3f} s, {r['iterations']} it"
                        B.log(f"matrix {name} {objective} {p}/{j}/{init}: {status}")
    return out


ROBUST_METHODS = [("none", []), ("gnc_tls (chordal start)", ["--robust=gnc_tls"]),
                  ("gnc_tls (trusted tree)", ["--robust=gnc_tls", "--gnc_start=trusted_tree"]),
                  ("gnc_tls (least squares)", ["--robust=gnc_tls", "--gnc_start=least_squares"])]


def run_robust(tools, args):
    """Generated planar worlds with a growing share of wrong loop closures:
    ATE of each method against the outlier-free solve's, and precision and
    recall of its classification."""
    out = []
    for shape in args.robust_shapes.split(","):
        for ratio in [float(r) for r in args.robust_ratios.split(",")]:
            for seed in range(1, args.robust_seeds + 1):
                name = f"robust-{shape}-{ratio}-{seed}"
                graph, truth = tools.generate(name, [f"--shape={shape}", f"--seed={seed}",
                                                     f"--outlier_ratio={ratio}", "--poses=3000"])
                inliers = os.path.join(tools.work, name + "_inliers.g2o")
                if not os.path.exists(inliers):
                    subprocess.run([tools.generate_bin, f"--shape={shape}", f"--seed={seed}",
                                      f"--outlier_ratio={ratio}", "--poses=3000",
                                      f"--output_inliers={inliers}"], check=True, stdout=subprocess.DEVNULL)
                clean = tools.solve(inliers, [f"--ground_truth={truth}"])
                for method, flags in ROBUST_METHODS:
                    r = tools.solve(graph, flags + [f"--ground_truth={truth}"])
                    out.append({"shape": shape, "ratio": ratio, "seed": seed, "method": method,
                                "ate": r.get("ate_rmse_m"), "clean_ate": clean.get("ate_rmse_m"),
                                "precision": r.get("outlier_precision"), "recall": r.get("outlier_recall"),
                                "wall": r.get("wall"), "clean_wall": clean.get("wall"), "error": r.get("error")})
            B.log(f"robust {shape} {ratio}: done")
    return out


def robust_section(rows):
    lines = ["## Wrong loop closures (generated planar worlds, 3000 poses)", "",
             "Per shape and share of loop closures replaced by random poses, the median over seeds of: "
             "ATE / the ATE of the solve of the same graph without its wrong closures (1.00 = as good as "
             "knowing them), precision / recall of the edges judged outliers, and wall time / the "
             "outlier-free solve's.", "",
             "| shape | wrong | method | ATE ratio | precision | recall | time ratio |",
             "|---|---:|---|---:|---:|---:|---:|"]
    keys = []
    for r in rows:
        key = (r["shape"], r["ratio"], r["method"])
        if key not in keys:
            keys.append(key)
    for shape, ratio, method in keys:
        runs = [r for r in rows if (r["shape"], r["ratio"], r["method"]) == (shape, ratio, method)
                and r["ate"] is not None and r["clean_ate"]]
        if not runs:
            lines.append(f"| {shape} | {ratio:.0%} | {method} | error | | | |")
            continue
        med = lambda values: statistics.median(values) if values else None
        ate = med([r["ate"] / r["clean_ate"] for r in runs])
        prec = med([r["precision"] for r in runs if r["precision"] is not None])
        rec = med([r["recall"] for r in runs if r["recall"] is not None])
        t = med([r["wall"] / r["clean_wall"] for r in runs])
        lines.append(f"| {shape} | {ratio:.0%} | {method} | {ate:.3g} | {g(prec, 4) if prec is not None else '–'} | "
                     f"{g(rec, 4) if rec is not None else '–'} | {t:.2f} |")
    lines.append("")
    return lines


BASIN_LINES = [("se2", "analytic", "file"), ("se2_left", "analytic", "file"),
               ("angle_r2", "analytic", "file"), ("angle_r2", "autodiff", "file"),
               ("se2", "analytic", "chordal")]


def run_basin(tools, args):
    """As the 3-D suite's basin: the graph's rotation noise grows; a solve
    succeeds when it reaches the cost of the solve started from the truth."""
    iterations = [f"--max_iterations={args.basin_max_iterations}"]
    out = {"graph": args.basin_graph, "seeds": args.basin_seeds, "runs": [],
           "lines": ["/".join(line) for line in BASIN_LINES]}
    for level in B.basin_levels(args.basin_levels):
        for seed in range(1, args.basin_seeds + 1):
            name = f"basin-{level:.4f}-{seed}"
            noisy, truth = tools.generate(name, args.basin_graph.split() + [f"--seed={seed}",
                                                                          f"--rotation_sigma={level}"])
            start = os.path.join(tools.work, name + "_start.g2o")
            B.compose_truth_start(noisy, truth, start)
            ref = tools.solve(start, ["--init=file"] + iterations)
            entry = {"sigma": level, "seed": seed, "reference": ref.get("final_cost"), "results": {}}
            for p, j, init in BASIN_LINES:
                r = tools.solve(noisy, [f"--parametrization={p}", f"--jacobians={j}", f"--init={init}"] +
                                iterations)
                entry["results"][f"{p}/{j}/{init}"] = {k: r.get(k) for k in (
                    "final_cost", "iterations", "termination", "usable", "error")}
            for path in (noisy, truth, start):
                os.remove(path)
            out["runs"].append(entry)
        B.log(f"basin {level}: done")
    return out


def g(x, digits=6):
    return B.g(x, digits)


def optimum_section(rows):
    lines = ["## SE-Sync's objective: liegraph reaches the certified optimum", "",
             "`liegraph_solve --objective=chordal` (chordal start, SE(2) right parametrization, analytic "
             "Jacobians) against f* from `../shared/datasets/README.md`. SE-Sync's times are its "
             "single-threaded ones on this machine class from the same README (not measured in this run).",
             "", "| graph | f* (SE-Sync) | liegraph f | (f − f*)/f* | iterations | wall (median) | SE-Sync |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        if "error" in r:
            lines.append(f"| {r['dataset']} | {OPTIMA[r['dataset']]} | {r['error']} | | | | |")
            continue
        f = r["chordal_final"]
        gap = (f - OPTIMA[r["dataset"]]) / OPTIMA[r["dataset"]]
        lines.append(f"| {r['dataset']} | {OPTIMA[r['dataset']]} | {f:.7g} | {gap:+.1e} | {r['iterations']} | "
                     f"{r['wall']:.3f} s | {SESYNC_SECONDS[r['dataset']]} s |")
    lines.append("")
    return lines


def matrix_section(rows):
    lines = ["## Parametrizations, derivatives, starts", "",
             "Median wall time of the whole process; ratio = this configuration's wall time / the Ceres "
             "`pose_graph_2d` configuration's (g2o error, angle + R², autodiff, the file's poses, Ceres' "
             "trust region; from odometry on edge-only files), measured in the same run. χ² is g2o's "
             "(EdgeSE2). **bold**: liegraph_solve's default. The baseline runs liegraph's g2o residual, "
             "[R_Zᵀ(R_iᵀ(t_j − t_i) − t_Z); θ]; Ceres' example writes R_iᵀ(t_j − t_i) − t_Z, the same "
             "norm for isotropic translation information, otherwise a rotation of it.", ""]
    by_graph = {}
    for r in rows:
        by_graph.setdefault(r["dataset"], []).append(r)
    for name, cells in by_graph.items():
        base = next((c for c in cells if c.get("baseline")), None)
        base_wall = base["wall"] if base and "error" not in base else None
        best = min((c["g2o_chi2_final"] for c in cells if "error" not in c), default=None)
        lines += [f"### {name}", "", "| objective | parametrization | jacobians | init | wall | ratio | "
                  "iterations | termination | g2o χ² | vs best χ² |", "|---|---|---|---|---:|---:|---:|---|---:|---:|"]
        for c in cells:
            key = (c["objective"], c["parametrization"], c["jacobians"], c["init"])
            label = " | ".join(key)
            if key == tuple(DEFAULT.values()):
                label = " | ".join(f"**{k}**" for k in key)
            if c.get("baseline"):
                label += " (Ceres example)"
            if "error" in c:
                lines.append(f"| {label} | {c['error']} | | | | | |")
                continue
            ratio = f"{c['wall'] / base_wall:.2f}" if base_wall else "–"
            rel = (c["g2o_chi2_final"] - best) / best if best else float("nan")
            lines.append(f"| {label} | {c['wall']:.3f} s | {ratio} | {c['iterations']} | {c['termination']} | "
                         f"{c['g2o_chi2_final']:.7g} | {rel:+.1e} |")
        lines.append("")
    return lines


def targets_section(matrix):
    lines = ["## Targets (issue \"Planar pose graphs\")", "",
             "Default = `liegraph_solve` with no flags (g2o objective, chordal start, se2, analytic). "
             "Ceres = the pose_graph_2d configuration. Same run, medians. The solve time is the "
             "initialisation plus Ceres' `Solve()` (what the example times: its summary's total "
             "time), both sides on one Ceres thread (the example's setting, and liegraph's below "
             "4·10⁵ residuals). Wall is the whole process: it adds the same fixed cost to both "
             "sides (start-up, reading, building the problem, metrics, output; 15–25 ms on the "
             "small graphs).", "",
             "| graph | solve: default / Ceres | ratio (target ≤ 0.5) | wall: default / Ceres | wall ratio | "
             "default χ² | Ceres χ² | best χ² of any cell |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    by_graph = {}
    for r in matrix:
        by_graph.setdefault(r["dataset"], []).append(r)
    for name, cells in by_graph.items():
        d = next((c for c in cells if (c["objective"], c["parametrization"], c["jacobians"], c["init"])
                  == tuple(DEFAULT.values())), None)
        b = next((c for c in cells if c.get("baseline")), None)
        best = min((c["g2o_chi2_final"] for c in cells if "error" not in c), default=float("nan"))
        if not d or not b or "error" in d or "error" in b:
            lines.append(f"| {name} | | | | | | | |")
            continue
        if "init_plus_solve" not in d or "init_plus_solve" not in b:
            # Written before the per-run sums were kept: the sum of the medians
            # is a different statistic, so refuse rather than print it here.
            raise SystemExit(f"planar benchmark: {name}: results have no 'init_plus_solve' "
                             "(written by an older version); measure again without --report_only")
        d_inner = d["init_plus_solve"]
        b_inner = b["init_plus_solve"]
        lines.append(f"| {name} | {d_inner * 1e3:.1f} / {b_inner * 1e3:.1f} ms | {d_inner / b_inner:.2f} | "
                     f"{d['wall']:.3f} / {b['wall']:.3f} s | {d['wall'] / b['wall']:.2f} | "
                     f"{d['g2o_chi2_final']:.7g} | {b['g2o_chi2_final']:.7g} ({b['termination']}) | {best:.7g} |")
    lines.append("")
    return lines


def basin_section(basin):
    lines = [f"## Basin: `liegraph_generate {basin['graph']}`, growing rotation noise", "",
             "Per level, the share of seeds whose solve (default objective, 200 iterations at most) "
             "reaches the cost of the solve started from the true poses (to 1e-6 relative).", "",
             "| σ_rotation (rad) | " + " | ".join(basin["lines"]) + " |",
             "|---:|" + "---:|" * len(basin["lines"])]
    for level in sorted({r["sigma"] for r in basin["runs"]}):
        runs = [r for r in basin["runs"] if r["sigma"] == level]
        cells = [f"{sum(B.basin_success(r, line) for r in runs)}/{len(runs)}" for line in basin["lines"]]
        lines.append(f"| {g(level, 3)} | " + " | ".join(cells) + " |")
    lines.append("")
    return lines


def write_report(results, path):
    m = results["machine"]
    lines = ["# Planar benchmark", "",
             f"Generated by `{results['command']}` on {m['date']} ({m['nproc']} cores, {m['cpu']}); "
             f"{results.get('total_runs', 0)} runs in {results.get('elapsed', 0) / 60:.1f} min, "
             f"{results.get('polluted_runs', 0)} of them while a compiler was running.", ""]
    if "optimum" in results:
        lines += optimum_section(results["optimum"])
    if "matrix" in results:
        lines += targets_section(results["matrix"])
        lines += matrix_section(results["matrix"])
    if "robust" in results:
        lines += robust_section(results["robust"])
    if "basin" in results:
        lines += basin_section(results["basin"])
    B.write_atomically(path, "\n".join(lines))


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--cell_budget", type=float, default=20.0)
    parser.add_argument("--timeout", type=float, default=300.0)
    parser.add_argument("--build", default=os.path.join(root, "build-bench"))
    parser.add_argument("--datasets", default=os.path.join(root, "..", "shared", "datasets"))
    parser.add_argument("--work", default="/tmp/liegraph-bench-planar")
    parser.add_argument("--report", default=os.path.join(root, "bench", "planar.md"))
    parser.add_argument("--sections", default="optimum,matrix,robust,basin")
    parser.add_argument("--robust_shapes", default="manhattan,city")
    parser.add_argument("--robust_ratios", default="0,0.2,0.5,0.7,0.9")
    parser.add_argument("--robust_seeds", type=int, default=3)
    parser.add_argument("--basin_graph", default="--shape=manhattan --poses=500")
    parser.add_argument("--basin_levels", default="0.05,0.1,0.2,0.3,0.5,0.7,1")
    parser.add_argument("--basin_seeds", type=int, default=10)
    parser.add_argument("--basin_max_iterations", type=int, default=200)
    parser.add_argument("--report_only", action="store_true")
    parser.add_argument("--command", default="")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    results_path = os.path.join(args.work, "planar_results.json")
    if args.report_only:
        with open(results_path) as f:
            results = json.load(f)
    else:
        started = time.monotonic()
        tools = B.Tools(args.build, args.work, args.timeout)
        sections = set(args.sections.split(","))
        results = {"machine": B.machine_info(), "command": args.command or "scripts/benchmark-planar.sh"}
        datasets = graphs(args, tools)
        if "optimum" in sections:
            results["optimum"] = run_optimum(tools, datasets, args)
        if "matrix" in sections:
            results["matrix"] = run_matrix(tools, datasets, args)
        if "robust" in sections:
            results["robust"] = run_robust(tools, args)
        if "basin" in sections:
            results["basin"] = run_basin(tools, args)
        results["elapsed"] = time.monotonic() - started
        results["polluted_runs"] = tools.polluted_runs
        results["total_runs"] = tools.runs
        B.write_atomically(results_path, json.dumps(results))
    write_report(results, args.report)
    B.log(f"planar benchmark: wrote {args.report}")


if __name__ == "__main__":
    main()
