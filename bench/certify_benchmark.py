#!/usr/bin/env python3
"""liegraph certification benchmark: time to a certified optimum of the
SE-Sync objective; writes bench/certify.md.

For every public graph (3-D and planar, from ../shared/datasets when
present) and generated graph up to high noise, median wall time of --runs
runs each:
  chordal            liegraph_solve --objective=chordal (Newton's method on
                     3-D graphs, Ceres on planar ones: chordal_solver auto)
  chordal --certify  the same with the certificate (polished and certified
                     again when the first certificate fails)
  chordal, ceres     --objective=chordal --chordal_solver=ceres: Ceres' LM,
                     the baseline for the time to a certified optimum
and, for the default objective, the cost of --certify's chordal stage:
  default            liegraph_solve (se3log / g2o)
  default --certify  chordal stage, certificate, then the default objective
Deliberately bad starts (--init=file on torus3D and MIT, odometry on
torus3D and a noisy grid) show the certificate refusing where a local
solver stops, and the Riemannian staircase (on by default with --certify)
escaping to the certified optimum.

SE-Sync's times are those of ../shared/datasets/README.md and issue 13
(single-threaded, the same machine class), not measured in this run.
Reuses bench/benchmark.py's runner (Tools, cell).
"""
import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchmark as B  # noqa: E402

PUBLIC = ["sphere2500", "torus3D", "parking-garage", "smallGrid3D", "tinyGrid3D",
          "intel", "MIT", "CSAIL", "manhattan", "city10000", "kitti_00"]
# f* as recorded in ../shared/datasets/README.md (SE-Sync runs).
RECORDED = {"sphere2500": 1687.006, "torus3D": 24227.04, "parking-garage": 1.262485,
            "smallGrid3D": 1025.398, "tinyGrid3D": 18.5194, "intel": 52.34823,
            "MIT": 61.15412, "CSAIL": 31.70372, "manhattan": 6431.391,
            "city10000": 638.6246, "kitti_00": 125.6982}
SESYNC_SECONDS = {"sphere2500": 1.04, "torus3D": 1.88, "parking-garage": 0.77,
                  "smallGrid3D": 0.07, "intel": 0.22, "MIT": 0.11, "CSAIL": 0.13,
                  "manhattan": 0.48, "city10000": 2.3, "kitti_00": 0.48}
GENERATED = {
    "gen-sphere": ["--shape=sphere", "--seed=1"],
    "gen-sphere-noisy": ["--shape=sphere", "--seed=1", "--translation_sigma=1",
                         "--rotation_sigma=0.03"],
    "gen-sphere-noisier": ["--shape=sphere", "--seed=1", "--translation_sigma=2",
                           "--rotation_sigma=0.1"],
    "gen-grid": ["--shape=grid", "--seed=1"],
    "gen-grid-noisy": ["--shape=grid", "--seed=1", "--translation_sigma=0.5",
                       "--rotation_sigma=0.1"],
    "gen-random": ["--shape=random", "--seed=1"],
    "gen-manhattan": ["--shape=manhattan", "--seed=1"],
}
# Starts where a local solver may stop short: each runs with the staircase
# (the default) and, for the refusal it escapes, once with --nostaircase.
BAD_STARTS = [("torus3D", ["--init=file"]), ("torus3D", ["--init=file", "--nostaircase"]),
              ("torus3D", ["--init=odometry"]), ("MIT", ["--init=file"]),
              ("MIT", ["--init=file", "--nostaircase"]),
              ("gen-grid-noisy", ["--init=odometry"])]


def graphs(args, tools):
    out = []
    for name in PUBLIC:
        path = os.path.join(args.datasets, name + ".g2o")
        if os.path.exists(path):
            out.append((name, path))
        else:
            B.log(f"certify benchmark: {path} is absent: skipped")
    for name, flags in GENERATED.items():
        graph, _ = tools.generate(name, flags)
        out.append((name, graph))
    return out


def run(tools, datasets, args):
    rows = []
    for name, path in datasets:
        cells = {}
        for label, flags in [("chordal", ["--objective=chordal"]),
                             ("chordal_ceres", ["--objective=chordal", "--chordal_solver=ceres"]),
                             ("chordal_certify", ["--objective=chordal", "--certify"]),
                             ("default", []), ("default_certify", ["--certify"])]:
            cells[label] = B.slim(B.cell(tools, path, flags + args.extra, args.runs,
                                         args.cell_budget))
        rows.append({"dataset": name, "cells": cells})
        c = cells["chordal_certify"]
        B.log(f"certify {name}: {c.get('error') or (c['certified'], c['chordal_final'], c['wall'])}")
    bad = []
    paths = dict(datasets)
    for name, flags in BAD_STARTS:
        if name not in paths:
            continue
        r = B.slim(B.cell(tools, paths[name], ["--objective=chordal", "--certify"] + flags,
                          1, args.cell_budget))
        bad.append({"dataset": name, "flags": flags, "cell": r})
        B.log(f"bad start {name} {flags}: {r.get('error') or r['certified']}")
    return rows, bad


def g(x, digits=7):
    return f"{x:.{digits}g}"


def staircase_seconds(c):
    return c.get("staircase_seconds", 0.0) if c.get("staircase_ran") else 0.0


def certificate_cells(c):
    if "error" in c:
        return [c["error"]] + [""] * 7
    verdict = "yes" if c["certified"] else "**no**"
    lam = ("= " if c.get("min_eigenvalue_exact") else "≥ ") + f"{c['min_eigenvalue']:.1e}"
    return [verdict, f"{c['relative_suboptimality_bound']:.1e}", lam,
            f"{c['iterations']} (+{c['certificate_polish_iterations']})",
            f"{c['solve_seconds']:.3f}", f"{c['certify_seconds']:.3f}",
            f"{staircase_seconds(c):.3f}"]


def write_report(results, path):
    m = results["machine"]
    lines = ["# Certified optimality benchmark", "",
             f"Generated by `{results['command']}` on {m['date']} ({m['nproc']} cores, {m['cpu']}); "
             f"{results.get('total_runs', 0)} runs in {results.get('elapsed', 0) / 60:.1f} min, "
             f"{results.get('polluted_runs', 0)} of them while a compiler was running. "
             "Wall times are medians of the runs of each cell (the whole process); the ratios are "
             "against cells measured in the same run. SE-Sync's seconds are not from this run: "
             "they are the single-threaded times recorded in ../shared/datasets/README.md and "
             "issue 13.", "",
             "## Time to a certified optimum of the SE-Sync objective", "",
             "`--objective=chordal --certify` (Newton's method on 3-D graphs, Ceres on planar "
             "ones) against `--objective=chordal` without the certificate (\"plain\") and "
             "against Ceres' LM on the same objective, `--chordal_solver=ceres` (\"LM\", "
             "no certificate). f is the certified value; \"vs recorded\" is its relative "
             "difference from the f* recorded for the file. Iterations: the solve's (+ the "
             "polish's, when the first certificate failed); LM's in the next column. The "
             "staircase column is the time of the Riemannian staircase, 0 where the first "
             "certificate (or its polish) succeeded.", "",
             "| graph | poses | f | vs recorded | certified | bound (rel.) | λ_min(Q − Λ) | "
             "iterations | solve s | verify s | staircase s | wall certify s | wall plain s | "
             "certify / plain | LM iterations | wall LM s | certify / LM | SE-Sync s (recorded) |",
             "|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for row in results["rows"]:
        name = row["dataset"]
        c = row["cells"]["chordal_certify"]
        p = row["cells"]["chordal"]
        lm = row["cells"]["chordal_ceres"]
        if "error" in c or "error" in p or "error" in lm:
            lines.append(f"| {name} | {c.get('error') or p.get('error') or lm.get('error')} |"
                         + " |" * 16)
            continue
        recorded = RECORDED.get(name)
        versus = f"{(c['chordal_final'] - recorded) / recorded:+.1e}" if recorded else "—"
        sesync = SESYNC_SECONDS.get(name)
        lines.append("| " + " | ".join(
            [name, str(c["poses"]), g(c["chordal_final"]), versus] + certificate_cells(c) +
            [f"{c['wall']:.3f}", f"{p['wall']:.3f}", f"{c['wall'] / p['wall']:.2f}",
             str(lm["iterations"]), f"{lm['wall']:.3f}", f"{c['wall'] / lm['wall']:.2f}",
             f"{sesync:.2f}" if sesync else "—"]) + " |")
    lines += ["", "## What `--certify` costs the default objective", "",
              "`--certify` with the default objective first solves the chordal objective, "
              "certifies it, then solves the default objective from there.", "",
              "| graph | default wall s | with --certify s | ratio | certified | final cost "
              "(same?) |", "|---|---:|---:|---:|---|---|"]
    for row in results["rows"]:
        d = row["cells"]["default"]
        dc = row["cells"]["default_certify"]
        if "error" in d or "error" in dc:
            lines.append(f"| {row['dataset']} | {d.get('error') or dc.get('error')} | | | | |")
            continue
        same = abs(dc["final_cost"] - d["final_cost"]) <= 1e-6 * max(d["final_cost"], 1e-300)
        lines.append(f"| {row['dataset']} | {d['wall']:.3f} | {dc['wall']:.3f} | "
                     f"{dc['wall'] / d['wall']:.2f} | {'yes' if dc['certified'] else '**no**'} | "
                     f"{g(dc['final_cost'])} vs {g(d['final_cost'])} ({'yes' if same else '**no**'}) |")
    if results.get("bad"):
        lines += ["", "## Bad starts", "",
                  "`--objective=chordal --certify` from a start where a local solver may stop "
                  "short (one run each). \"refused\": the critical point the first solve "
                  "stopped at and the λ_min of its certificate, when it was refused; then the "
                  "ranks the staircase climbed and where its rounded, refined poses ended. "
                  "Termination is the last solve's (with --nostaircase the only one; with the "
                  "staircase its polish's). Iterations are those of the rank-d "
                  "solves (+ the polishes'); the ranks column has the staircase's Newton "
                  "iterations at the lifted ranks + at rank d after rounding.", "",
                  "| graph | start | termination | refused f (λ_min) | ranks climbed (Newton it.) | "
                  "f | vs recorded | certified | bound (rel.) | λ_min(Q − Λ) | iterations | "
                  "solve s | verify s | staircase s | wall s |",
                  "|---|---|---|---|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|"]
        for b in results["bad"]:
            c = b["cell"]
            if "error" in c:
                lines.append(f"| {b['dataset']} | {' '.join(b['flags'])} | {c['error']} |" + " |" * 12)
                continue
            refused, climbed = "—", "—"
            if c.get("staircase_ran"):
                refused = (f"{g(c['staircase_start_objective'])} "
                           f"({c['staircase_start_min_eigenvalue']:.1e})")
                ranks = [int(r[0]) for r in c.get("staircase_ranks", [])]
                climbed = (", ".join(map(str, ranks)) or "none") + \
                    f" ({c['staircase_newton_iterations']} + {c['staircase_refinement_iterations']})"
            elif not c["certified"]:
                refused = f"{g(c['chordal_final'])} ({c['min_eigenvalue']:.1e})"
            recorded = RECORDED.get(b["dataset"])
            versus = f"{(c['chordal_final'] - recorded) / recorded:+.1e}" if recorded else "—"
            lines.append("| " + " | ".join([b["dataset"], " ".join(b["flags"]), c["termination"],
                                            refused, climbed,
                                            g(c["chordal_final"]), versus] +
                                           certificate_cells(c) + [f"{c['wall']:.3f}"]) + " |")
    B.write_atomically(path, "\n".join(lines) + "\n")


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--cell_budget", type=float, default=60.0)
    parser.add_argument("--timeout", type=float, default=600.0)
    parser.add_argument("--build", default=os.path.join(root, "build-bench"))
    parser.add_argument("--datasets", default=os.path.join(root, "..", "shared", "datasets"))
    parser.add_argument("--work", default="/tmp/liegraph-bench-certify")
    parser.add_argument("--report", default=os.path.join(root, "bench", "certify.md"))
    parser.add_argument("--extra", default="", help="flags added to every run")
    parser.add_argument("--report_only", action="store_true")
    parser.add_argument("--command", default="")
    args = parser.parse_args()
    args.extra = args.extra.split()
    os.makedirs(args.work, exist_ok=True)
    results_path = os.path.join(args.work, "certify_results.json")
    if args.report_only:
        with open(results_path) as f:
            results = json.load(f)
    else:
        started = time.monotonic()
        tools = B.Tools(args.build, args.work, args.timeout)
        results = {"machine": B.machine_info(),
                   "command": args.command or "scripts/benchmark-certify.sh"}
        results["rows"], results["bad"] = run(tools, graphs(args, tools), args)
        results["elapsed"] = time.monotonic() - started
        results["polluted_runs"] = tools.polluted_runs
        results["total_runs"] = tools.runs
        B.write_atomically(results_path, json.dumps(results))
    write_report(results, args.report)
    B.log(f"certify benchmark: wrote {args.report}")


if __name__ == "__main__":
    main()
