#!/usr/bin/python3
"""Plots for bench/report.md from the results.json that bench/benchmark.py
writes: convergence per dataset, basin curves, scale (log-log) and
trajectories before / after. Small PNGs (low dpi) meant to be committed.

Usage: scripts/plot_benchmark.py RESULTS_JSON PLOTS_DIR
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PARAMETRIZATIONS = ["se3", "se3_left", "so3xr3", "quaternion"]
COLORS = {"se3": "tab:blue", "se3_left": "tab:orange", "so3xr3": "tab:green", "quaternion": "tab:red",
          "quaternion/autodiff": "black"}
DPI = 72
# The runner's definition of a basin success (one place for both).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench"))
from benchmark import basin_success  # noqa: E402


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def plot_convergence(results, out_dir):
    traces = results.get("traces") or {}
    for dataset in results.get("convergence_datasets", []):
        lines = {k: v for k, v in traces.items() if k.split("|")[0] == dataset}
        if not lines:
            continue
        fig, (by_iteration, by_time) = plt.subplots(1, 2, figsize=(9, 3.4))
        for key, trace in sorted(lines.items()):
            _, p, j, init = key.split("|")
            if not trace:
                continue
            rows = np.array(trace, dtype=float)
            # Only accepted steps change the cost; the start is row 0.
            keep = (rows[:, 5] > 0) | (rows[:, 0] == 0)
            rows = rows[keep]
            cost = np.maximum(rows[:, 1], 1e-300)
            label = f"{p}/{j}" if j == "autodiff" else p
            color = COLORS["quaternion/autodiff"] if j == "autodiff" else COLORS[p]
            style = "-" if init == "file" else "--"
            by_iteration.plot(rows[:, 0], cost, style, color=color, lw=1.2,
                              label=f"{label}, {init}")
            by_time.plot(np.maximum(rows[:, 4], 1e-4), cost, style, color=color, lw=1.2)
        for axis in (by_iteration, by_time):
            axis.set_yscale("log")
            axis.grid(True, which="both", alpha=0.3)
            axis.set_ylabel("cost ½Σ‖r‖² (se3log)")
        by_iteration.set_xlabel("iteration")
        by_time.set_xlabel("Ceres cumulative time, s")
        by_time.set_xscale("log")
        by_iteration.legend(fontsize=6, ncol=2)
        fig.suptitle(f"{dataset}: convergence", fontsize=10)
        save(fig, os.path.join(out_dir, f"convergence-{dataset}.png"))


def plot_basin(results, out_dir):
    basin = results.get("basin")
    if not basin:
        return
    fig, axis = plt.subplots(figsize=(6, 3.6))
    for line in basin["lines"]:
        rates = []
        for sigma in basin["levels"]:
            entries = [e for e in basin["runs"] if e["sigma"] == sigma]
            rates.append(sum(basin_success(e, line) for e in entries) / max(1, len(entries)))
        p, j, init = line.split("/")
        style = "o-" if init == "file" else "s:"
        if init == "chordal":
            color = "gray"
        elif j == "autodiff":
            color, style = COLORS["quaternion/autodiff"], "^--"
        else:
            color = COLORS[p]
        axis.plot(basin["levels"], rates, style, color=color, ms=3, label=f"{p}, {j}, init {init}")
    axis.set_xscale("log")
    axis.set_xlabel("rotation noise σ per measurement, rad")
    axis.set_ylabel(f"success rate ({basin['seeds']} seeds)")
    axis.set_ylim(-0.03, 1.03)
    axis.grid(True, which="both", alpha=0.3)
    axis.legend(fontsize=7)
    axis.set_title("basin of convergence", fontsize=10)
    save(fig, os.path.join(out_dir, "basin.png"))


def plot_scale(results, out_dir):
    rows = [r for r in (results.get("scale") or []) if "error" not in r and "skipped" not in r]
    if not rows:
        return
    fig, (times, mem) = plt.subplots(1, 2, figsize=(9, 3.6))
    configs = sorted({r.get("config", "default") for r in rows})
    colors = iter(["tab:blue", "tab:orange", "tab:green", "tab:red"])
    for config in configs:
        cr = sorted((r for r in rows if r.get("config", "default") == config), key=lambda r: r["edges"])
        edges = np.array([r["edges"] for r in cr], dtype=float)
        total = np.array([r["wall"] for r in cr])
        per_iteration = np.array([r["solve_seconds"] / max(1, r["iterations"]) for r in cr])
        color = next(colors)
        for values, kind, style in ((total, "total", "o-"), (per_iteration, "per iteration", "s--")):
            label = f"{config}, {kind}"
            if len(cr) >= 2:
                slope = np.polyfit(np.log(edges), np.log(values), 1)[0]
                label += f" (∝ edges^{slope:.2f})"
            times.loglog(edges, values, style, color=color, ms=4, label=label)
        mem.loglog(edges, [r["peak_rss_mb"] for r in cr], "o-", color=color, label=config)
    times.axhline(60, color="red", lw=0.8, ls=":", label="60 s target")
    times.set_xlabel("edges")
    times.set_ylabel("seconds")
    times.grid(True, which="both", alpha=0.3)
    times.legend(fontsize=6)
    mem.axhline(4096, color="red", lw=0.8, ls=":", label="4 GiB target")
    mem.set_xlabel("edges")
    mem.set_ylabel("peak RSS, MB")
    mem.grid(True, which="both", alpha=0.3)
    mem.legend(fontsize=7)
    fig.suptitle("generated grids", fontsize=10)
    save(fig, os.path.join(out_dir, "scale.png"))


def plot_trajectories(results, out_dir):
    for dataset, runs in (results.get("trajectories") or {}).items():
        if not runs:
            continue
        fig, axes = plt.subplots(1, len(runs), figsize=(3.2 * len(runs), 3.3))
        axes = np.atleast_1d(axes)
        for axis, (label, run) in zip(axes, runs.items()):
            xs, ys = run["xy"]
            axis.plot(xs, ys, "-", lw=0.4, color="tab:blue")
            axis.set_aspect("equal", adjustable="datalim")
            chi2 = run["g2o_chi2"]
            axis.set_title(f"{label}\ng2o χ² {chi2:.4g}" if math.isfinite(chi2) else label, fontsize=8)
            axis.tick_params(labelsize=6)
        fig.suptitle(f"{dataset}: x–y projection", fontsize=10)
        save(fig, os.path.join(out_dir, f"trajectory-{dataset}.png"))


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        results = json.load(f)
    out_dir = sys.argv[2]
    os.makedirs(out_dir, exist_ok=True)
    plot_convergence(results, out_dir)
    plot_basin(results, out_dir)
    plot_scale(results, out_dir)
    plot_trajectories(results, out_dir)


if __name__ == "__main__":
    main()
