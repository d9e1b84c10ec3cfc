#!/usr/bin/python3
"""Plots for bench/report.md from the results.json that bench/benchmark.py
writes: convergence per dataset (relative suboptimality), basin curves,
scale (log-log) and trajectories before / after. 150 dpi, page-wide, the
look of scripts/plot_style.py.

Usage: scripts/plot_benchmark.py RESULTS_JSON PLOTS_DIR
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_style  # noqa: E402
from plot_style import INIT_STYLES, PARAMETRIZATION_COLORS  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# The runner's definition of a basin success (one place for both).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench"))
from benchmark import basin_success  # noqa: E402

# Relative suboptimality below this is drawn on the floor line: it is the
# cost's rounding level (Ceres prints 10 digits), not a difference.
SUBOPTIMALITY_FLOOR = 1e-12


def accepted_rows(trace):
    """[iteration, cost, ..., cumulative time, accepted] rows of the steps
    that changed the cost, and the start (row 0)."""
    rows = np.array(trace, dtype=float)
    return rows[(rows[:, 5] > 0) | (rows[:, 0] == 0)]


def suboptimality(cost, best):
    return np.maximum((cost - best) / abs(best), SUBOPTIMALITY_FLOOR) if best else np.maximum(cost, SUBOPTIMALITY_FLOOR)


def line_look(parametrization, jacobians, init):
    autodiff = jacobians == "autodiff"
    color = PARAMETRIZATION_COLORS["quaternion/autodiff" if autodiff else parametrization]
    label = f"{parametrization}/autodiff" if autodiff else parametrization
    return color, INIT_STYLES.get(init, "-."), f"{label}, init {init}"


def plot_convergence(results, out_dir):
    traces = results.get("traces") or {}
    for dataset in results.get("convergence_datasets", []):
        lines = {k: accepted_rows(v) for k, v in traces.items() if k.split("|")[0] == dataset and v}
        if not lines:
            continue
        best = min(rows[:, 1].min() for rows in lines.values())
        fig, (by_iteration, by_time) = plot_style.figure(1, 2, height_per_row=3.2)
        for key, rows in sorted(lines.items()):
            _, p, j, init = key.split("|")
            color, style, label = line_look(p, j, init)
            gap = suboptimality(rows[:, 1], best)
            by_iteration.plot(rows[:, 0], gap, style, color=color, label=label)
            by_time.plot(np.maximum(rows[:, 4], 1e-4), gap, style, color=color)
        for axis in (by_iteration, by_time):
            axis.set_yscale("log")
            axis.set_ylim(bottom=SUBOPTIMALITY_FLOOR / 3)
            axis.axhline(SUBOPTIMALITY_FLOOR, color="black", lw=0.6, ls=":")
            axis.set_ylabel("(f − f_best) / f_best")
        by_iteration.set_xlabel("Levenberg–Marquardt iteration")
        by_time.set_xlabel("Ceres cumulative time (s)")
        by_time.set_xscale("log")
        handles, labels = by_iteration.get_legend_handles_labels()
        fig.suptitle(f"{dataset}: se3log cost f = ½Σ‖r‖², f_best = {best:.10g} (the lowest reached)\n"
                     f"dotted line: within {SUBOPTIMALITY_FLOOR:g} of f_best")
        plot_style.legend_below(fig, handles, labels, columns=3)
        plot_style.save(fig, os.path.join(out_dir, f"convergence-{dataset}.png"), tight=False)


def plot_basin(results, out_dir):
    basin = results.get("basin")
    if not basin:
        return
    fig, axis = plot_style.figure(height_per_row=3.6)
    for line in basin["lines"]:
        rates = []
        for sigma in basin["levels"]:
            entries = [e for e in basin["runs"] if e["sigma"] == sigma]
            rates.append(sum(basin_success(e, line) for e in entries) / max(1, len(entries)))
        p, j, init = line.split("/")
        color, style, label = line_look(p, j, init)
        axis.plot(basin["levels"], rates, style, color=color, marker="o" if init == "file" else "s", ms=3.5,
                  label=f"{label} ({j})" if j != "autodiff" else label)
    axis.set_xscale("log")
    axis.set_xlabel("rotation noise σ of each odometry measurement (rad)")
    axis.set_ylabel(f"success rate ({basin['seeds']} seeds)")
    axis.set_ylim(-0.03, 1.03)
    axis.grid(True, which="both")
    axis.legend(loc="lower left")
    axis.set_title("basin of convergence: reaching the reference optimum from the odometry start")
    plot_style.save(fig, os.path.join(out_dir, "basin.png"))


SCALE_COLORS = ["tab:blue", "tab:brown", "tab:pink", "tab:cyan"]  # one per linear-solver configuration


def plot_scale(results, out_dir):
    rows = [r for r in (results.get("scale") or []) if "error" not in r and "skipped" not in r]
    if not rows:
        return
    fig, (times, mem) = plot_style.figure(1, 2, height_per_row=3.6)
    configs = sorted({r.get("config", "default") for r in rows})
    for config, color in zip(configs, SCALE_COLORS):
        cr = sorted((r for r in rows if r.get("config", "default") == config), key=lambda r: r["edges"])
        edges = np.array([r["edges"] for r in cr], dtype=float)
        total = np.array([r["wall"] for r in cr])
        per_iteration = np.array([r["solve_seconds"] / max(1, r["iterations"]) for r in cr])
        for values, kind, style in ((total, "wall", "o-"), (per_iteration, "per LM iteration", "s-.")):
            label = f"{config}, {kind}"
            if len(cr) >= 2:
                slope = np.polyfit(np.log(edges), np.log(values), 1)[0]
                label += f" (∝ edges^{slope:.2f})"
            times.loglog(edges, values, style, color=color, ms=4, label=label)
        mem.loglog(edges, [r["peak_rss_mb"] for r in cr], "o-", color=color, label=config)
    times.axhline(60, color="red", lw=0.8, ls=":", label="60 s target")
    times.set_xlabel("edges")
    times.set_ylabel("time (s)")
    times.grid(True, which="major")
    mem.axhline(4096, color="red", lw=0.8, ls=":", label="4 GiB target")
    mem.set_xlabel("edges")
    mem.set_ylabel("peak resident memory (MB)")
    mem.grid(True, which="major")
    fig.suptitle("generated 3-D grids: time and memory against size")
    handles, labels = times.get_legend_handles_labels()
    plot_style.legend_below(fig, handles, labels, columns=1)
    plot_style.save(fig, os.path.join(out_dir, "scale.png"), tight=False)


def plot_trajectories(results, out_dir):
    for dataset, runs in (results.get("trajectories") or {}).items():
        if not runs:
            continue
        fig, axes = plot_style.figure(1, len(runs), height_per_row=3.0)
        axes = np.atleast_1d(axes)
        for axis, (label, run) in zip(axes, runs.items()):
            xs, ys = run["xy"]
            axis.plot(xs, ys, "-", lw=0.5, color=plot_style.EDGE_COLORS["trajectory"])
            axis.set_aspect("equal", adjustable="datalim")
            axis.set_xlabel("x (m)")
            axis.set_ylabel("y (m)")
            chi2 = run["g2o_chi2"]
            axis.set_title(f"{label}\ng2o χ² {chi2:.4g}" if math.isfinite(chi2) else label)
        fig.suptitle(f"{dataset}: positions, x–y projection")
        plot_style.save(fig, os.path.join(out_dir, f"trajectory-{dataset}.png"))


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        results = json.load(f)
    out_dir = sys.argv[2]
    plot_style.apply()
    os.makedirs(out_dir, exist_ok=True)
    plot_convergence(results, out_dir)
    plot_basin(results, out_dir)
    plot_scale(results, out_dir)
    plot_trajectories(results, out_dir)


if __name__ == "__main__":
    main()
