#!/usr/bin/python3
"""Draws a pose graph: the trajectory before and (given SOLVED) after, in three
projections (x-y, x-z, y-z) or a 3-D view; loop closures faint, the edges a
robust solve judged outliers (--outliers=SUMMARY.json) in red, the ground
truth (--ground_truth, rigidly aligned to each panel) in black. Each row's
title carries its costs, computed by liegraph_solve.

  scripts/plot-graph.py IN.g2o [SOLVED.g2o] [--ground_truth=T.g2o]
                        [--outliers=SUMMARY.json] [--view=projections|3d]
                        [--size=1200x800] -o OUT.png

Every file is first read by liegraph_solve, so a bad file gets the reader's
"file:line: what is wrong" and exit status 2. OUT.png is written atomically.
Needs Debian's /usr/bin/python3 with python3-matplotlib and python3-numpy.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_style  # noqa: E402
from plot_style import EDGE_COLORS  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

PROJECTIONS = ((0, 1, "x", "y"), (0, 2, "x", "z"), (1, 2, "y", "z"))


class InputError(Exception):
    """A message for the user; the script exits with status 2."""


def find_solve_binary(given):
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    for candidate in (given, os.environ.get("LIEGRAPH_SOLVE"),
                      os.path.join(root, "build", "solver", "liegraph_solve"), shutil.which("liegraph_solve")):
        if candidate and os.access(candidate, os.X_OK):
            return candidate
    raise InputError("liegraph_solve not found: build it (scripts/build.sh), or pass --solve_binary=PATH "
                     "or set LIEGRAPH_SOLVE")


def evaluate(solve_binary, path, ground_truth=None):
    """liegraph_solve's summary of the poses in `path`, as they are (no
    iteration): its reader checks the file, the summary has the costs."""
    command = [solve_binary, f"--input={path}", "--init=file", "--max_iterations=0", "--quiet",
               "--summary_json=-"]
    if ground_truth:
        command.append(f"--ground_truth={ground_truth}")
    run = subprocess.run(command, capture_output=True, text=True)
    if run.returncode != 0:
        message = run.stderr.strip().splitlines()
        text = message[-1] if message else f"liegraph_solve exited with status {run.returncode}"
        raise InputError(text.removeprefix("liegraph_solve: "))
    return json.loads(run.stdout)


def read_graph(path):
    """Positions by vertex id and the edges (from, to, line) of a g2o file
    that liegraph_solve has already accepted (3-D or planar)."""
    positions, edges = {}, []
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, start=1):
            fields = line.split()
            if not fields:
                continue
            if fields[0] == "VERTEX_SE3:QUAT":
                positions[int(fields[1])] = [float(v) for v in fields[2:5]]
            elif fields[0] == "VERTEX_SE2":  # planar: z = 0
                positions[int(fields[1])] = [float(v) for v in fields[2:4]] + [0.0]
            elif fields[0] in ("EDGE_SE3:QUAT", "EDGE_SE2"):
                edges.append((int(fields[1]), int(fields[2]), number))
    return positions, edges


def read_outliers(path):
    """(from, to, line) of each edge a robust solve judged an outlier, from
    its --summary_json."""
    try:
        with open(path) as f:
            summary = json.load(f)
    except OSError as error:
        raise InputError(f"{path}: cannot open: {error.strerror}")
    except json.JSONDecodeError as error:
        raise InputError(f"{path}:{error.lineno}: not JSON: {error.msg}")
    if "outlier_edges" not in summary:
        raise InputError(f"{path}: no \"outlier_edges\": not the --summary_json of a robust solve "
                         "(liegraph_solve --robust=gnc_tls)")
    return {(int(row[0]), int(row[1]), int(row[2])) for row in summary["outlier_edges"]}


def aligned(points, reference):
    """`points` moved by the rotation and translation that best fit them onto
    `reference` (least squares, Horn / Umeyama without scale)."""
    mean_p, mean_r = points.mean(axis=0), reference.mean(axis=0)
    u, _, vt = np.linalg.svd((reference - mean_r).T @ (points - mean_p))
    d = np.sign(np.linalg.det(u @ vt))
    rotation = u @ np.diag([1.0, 1.0, d]) @ vt
    return (points - mean_p) @ rotation.T + mean_r


def classify_edges(edges, outliers):
    """Edge kind per edge: odometry (consecutive ids), loop closure, outlier."""
    made_in_code = {(a, b) for a, b, line in outliers if line == 0}  # no file line to match
    kinds = []
    for a, b, line in edges:
        if (a, b, line) in outliers or (a, b) in made_in_code:
            kinds.append("outlier")
        elif abs(a - b) == 1:
            kinds.append("trajectory")
        else:
            kinds.append("loop closure")
    return kinds


EDGE_LOOK = {  # kind: line width, opacity, drawing order
    "loop closure": (0.3, 0.18, 1),
    "trajectory": (0.7, 0.9, 2),
    "outlier": (0.5, 0.45, 3),
}


def segments(positions, edges, kinds, kind):
    chosen = [(a, b) for (a, b, _), k in zip(edges, kinds) if k == kind]
    if not chosen:
        return None
    return np.array([[positions[a], positions[b]] for a, b in chosen])


def draw_projections(axes, positions, edges, kinds, truth):
    for axis, (i, j, name_i, name_j) in zip(axes, PROJECTIONS):
        if truth is not None:
            axis.plot(truth[:, i], truth[:, j], "-", lw=0.5, alpha=0.5, color=EDGE_COLORS["ground truth"],
                      zorder=0)
        for kind, (width, alpha, order) in EDGE_LOOK.items():
            lines = segments(positions, edges, kinds, kind)
            if lines is not None:
                axis.add_collection(LineCollection(lines[:, :, [i, j]], colors=EDGE_COLORS[kind],
                                                   linewidths=width, alpha=alpha, zorder=order))
        points = np.array(list(positions.values()))
        axis.scatter(points[:, i], points[:, j], s=0.5, color=EDGE_COLORS["trajectory"], alpha=0.5)
        axis.set_aspect("equal", adjustable="datalim")
        axis.set_xlabel(f"{name_i} (m)")
        axis.set_ylabel(f"{name_j} (m)")


def draw_3d(axis, positions, edges, kinds, truth):
    from mpl_toolkits.mplot3d.art3d import Line3DCollection
    if truth is not None:
        axis.plot(truth[:, 0], truth[:, 1], truth[:, 2], "-", lw=0.5, alpha=0.5,
                  color=EDGE_COLORS["ground truth"])
    for kind, (width, alpha, _) in EDGE_LOOK.items():
        lines = segments(positions, edges, kinds, kind)
        if lines is not None:
            axis.add_collection3d(Line3DCollection(lines, colors=EDGE_COLORS[kind], linewidths=width,
                                                   alpha=alpha))
    points = np.array(list(positions.values()))
    low, high = points.min(axis=0), points.max(axis=0)
    half = max((high - low).max() / 2, 1e-9)
    for setter, centre in zip((axis.set_xlim, axis.set_ylim, axis.set_zlim), (low + high) / 2):
        setter(centre - half, centre + half)
    axis.set_xlabel("x (m)")
    axis.set_ylabel("y (m)")
    axis.set_zlabel("z (m)")


def row_title(label, path, summary, lines):
    """The costs of one state: on one line, or on up to three (3-D view)."""
    parts = [f"{label} ({os.path.basename(path)})",
             f"g2o χ² {summary['g2o_chi2_final']:.6g}, "
             f"{summary.get('objective', 'se3log')} cost {summary['final_cost']:.6g}"]
    if "ate_rmse_m" in summary:
        parts.append(f"ATE {summary['ate_rmse_m']:.4g} m / {summary['rotation_rmse_deg']:.3g}°")
    return "\n".join(parts) if lines > 1 else parts[0] + ": " + ", ".join(parts[1:])


def parse_size(text):
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise InputError(f"--size={text}: expected WIDTHxHEIGHT in pixels, e.g. 1200x800")
    if not (100 <= width <= 20000 and 100 <= height <= 20000):
        raise InputError(f"--size={text}: each side must be 100 to 20000 pixels")
    return width, height


def load(args):
    """Everything the figure needs, every input checked first."""
    solve = find_solve_binary(args.solve_binary)
    states = [("start", args.input)] + ([("solved", args.solved)] if args.solved else [])
    summaries = [evaluate(solve, path, args.ground_truth) for _, path in states]
    positions, edges = read_graph(args.input)
    graphs = [positions]
    if args.solved:
        graphs.append(read_graph(args.solved)[0])
        if set(graphs[1]) != set(positions):
            raise InputError(f"{args.solved}: its vertex ids are not those of {args.input}")
    truth = None
    if args.ground_truth:
        truth_positions = read_graph(args.ground_truth)[0]
        ids = sorted(positions)
        if any(i not in truth_positions for i in ids):
            raise InputError(f"{args.ground_truth}: lacks vertices of {args.input}")
        truth = np.array([truth_positions[i] for i in ids])
    outliers = read_outliers(args.outliers) if args.outliers else set()
    return states, summaries, graphs, edges, classify_edges(edges, outliers), truth


def figure_for(args, rows):
    width, height = parse_size(args.size)
    fig = plt.figure(figsize=(width / plot_style.DPI, height / plot_style.DPI))
    if args.view == "3d":
        axes = [[fig.add_subplot(1, rows, r + 1, projection="3d")] for r in range(rows)]
    else:
        axes = [[fig.add_subplot(rows, 3, 3 * r + c + 1) for c in range(3)] for r in range(rows)]
    return fig, axes


def legend(fig, kinds, has_truth):
    present = [k for k in ("trajectory", "loop closure", "outlier") if k in kinds]
    names = {"trajectory": "odometry", "loop closure": "loop closure", "outlier": "judged an outlier"}
    handles = [Line2D([], [], color=EDGE_COLORS[k], lw=1.5) for k in present]
    labels = [f"{names[k]} ({kinds.count(k)})" for k in present]
    if has_truth:
        handles.append(Line2D([], [], color=EDGE_COLORS["ground truth"], lw=1.0))
        labels.append("ground truth (aligned)")
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), frameon=False)


def draw(args, states, summaries, graphs, edges, kinds, truth):
    fig, axes = figure_for(args, len(states))
    for row, ((label, path), summary, positions) in enumerate(zip(states, summaries, graphs)):
        ids = sorted(positions)
        points = np.array([positions[i] for i in ids])
        truth_here = aligned(truth, points) if truth is not None else None
        if args.view == "3d":
            draw_3d(axes[row][0], positions, edges, kinds, truth_here)
            axes[row][0].set_title(row_title(label, path, summary, lines=3))
        else:
            draw_projections(axes[row], positions, edges, kinds, truth_here)
            axes[row][1].set_title(row_title(label, path, summary, lines=1))
    loops = kinds.count("loop closure") + kinds.count("outlier")
    fig.suptitle(f"{os.path.basename(args.input)}: {len(graphs[0])} poses, {len(edges)} edges "
                 f"({loops} loop closures)")
    legend(fig, kinds, truth is not None)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    return fig


def save_atomically(fig, output):
    folder = os.path.dirname(os.path.abspath(output))
    handle, temporary = tempfile.mkstemp(prefix=".plot-graph-", suffix=".png", dir=folder)
    os.close(handle)
    try:
        fig.savefig(temporary, dpi=plot_style.DPI, format="png")
        os.replace(temporary, output)
    except BaseException:
        os.unlink(temporary)
        raise


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("input", metavar="IN.g2o", help="the graph (its poses are drawn as the start)")
    parser.add_argument("solved", metavar="SOLVED.g2o", nargs="?", help="the same graph solved (liegraph_solve --output)")
    parser.add_argument("--ground_truth", help="g2o file with the true poses (matched by id)")
    parser.add_argument("--outliers", help="--summary_json of a robust solve: its outlier_edges are drawn in red")
    parser.add_argument("--view", choices=("projections", "3d"), default="projections")
    parser.add_argument("--size", default="1200x800", help="WIDTHxHEIGHT of the PNG in pixels (150 dpi)")
    parser.add_argument("--solve_binary", help="liegraph_solve to read the files with (default: $LIEGRAPH_SOLVE, "
                        "then the build tree's, then PATH)")
    parser.add_argument("-o", "--output", required=True, metavar="OUT.png")
    args = parser.parse_args()
    plot_style.apply()
    try:
        parse_size(args.size)
        save_atomically(draw(args, *load(args)), args.output)
    except InputError as error:
        print(f"plot-graph.py: {error}", file=sys.stderr)
        sys.exit(2)
    except OSError as error:
        print(f"plot-graph.py: {error.filename or args.output}: {error.strerror}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
