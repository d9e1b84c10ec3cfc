#!/usr/bin/env python3
"""liegraph beside its peers in one run: every public graph solved by
liegraph (default, g2o objective, the Ceres-example configuration,
--certify) and by Ceres' pose_graph_2d/3d example, g2o's LM, GTSAM's
Gauss–Newton and LM and SE-Sync, alternating configuration by
configuration, medians of --runs wall times of the whole process. Each row
says what its program reached: the g2o χ² of its poses (evaluated by
liegraph from the poses it wrote, or as it printed it), SE-Sync's objective
and whether it is certified. Writes bench/peers.md.

Where the peers are: bench/peers.py (LIEGRAPH_PEERS or one variable per
peer). Files without vertex lines (CSAIL, manhattan, kitti_00) get the
odometry composition as their vertices, so that every program that starts
from the file's poses starts from the same ones; SE-Sync and liegraph's
--certify read the same cleaned copy (quaternions normalised, blank lines
gone; ../shared/datasets/README.md says why that matters).

Usage: scripts/benchmark-peers.sh [--runs=5] [--graphs=sphere2500,intel]
"""
import argparse
import datetime
import json
import os
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peers  # noqa: E402
from benchmark import Tools, is_planar, log, machine_info, write_atomically  # noqa: E402

GRAPHS_3D = ["sphere2500", "torus3D", "parking-garage", "smallGrid3D", "cubicle",
             "sphere_bignoise_vertex3"]
GRAPHS_2D = ["intel", "MIT", "CSAIL", "manhattan", "city10000", "kitti_00", "ais2klinik"]
SAME_CHI2 = 1e-5  # relative: "reaches the same χ²" (GTSAM's own stop)


def has_vertices(path):
    with open(path) as f:
        return any(line.startswith("VERTEX") for line in f)


def prepare(tools, name, source, work):
    """The file as liegraph writes it back: its vertex lines (the odometry
    composed, for an edge-only file), quaternions normalised, no blank
    lines. Every program that starts from a file's poses starts from this
    one, and SE-Sync and --certify read it."""
    start = os.path.join(work, name + "_start.g2o")
    if not os.path.exists(start):
        init = "file" if has_vertices(source) else "odometry"
        subprocess.run([tools.solve_bin, f"--input={source}", f"--init={init}", "--max_iterations=0",
                        "--information_fix=clamp", "--quiet", f"--output={start}"],
                       check=True, stdout=subprocess.DEVNULL)
    return start


def evaluator(tools):
    """The g2o χ² and SE-Sync objective of the poses in a g2o file."""
    def evaluate(path):
        r = tools.solve(path, ["--init=file", "--max_iterations=0", "--information_fix=clamp"])
        if "error" in r:
            return {"error": r["error"]}
        return {"g2o_chi2_final": r["g2o_chi2_final"], "chordal_final": r["chordal_final"]}
    return evaluate


def configurations(source, start, planar, found, tools, work, timeout):
    """[(label, start description, run())] for one graph."""
    evaluate = evaluator(tools)
    clamp = ["--information_fix=clamp"]

    def liegraph(path, flags):
        def run():
            r = tools.solve(path, flags + clamp)
            if "error" in r:
                return r
            out = {k: r.get(k) for k in ("wall", "iterations", "g2o_chi2_final", "chordal_final",
                                          "termination", "linear_solver")}
            out["certified"] = r.get("certified")
            return out
        return run

    rows = []
    if planar:
        rows += [("liegraph default", "chordal", liegraph(source, [])),
                 ("liegraph --init=file", "file", liegraph(start, ["--init=file"])),
                 ("liegraph --objective=chordal --certify", "chordal",
                  liegraph(start, ["--objective=chordal", "--certify"]))]
    else:
        rows += [("liegraph default", "chordal", liegraph(source, [])),
                 ("liegraph --objective=g2o", "chordal", liegraph(source, ["--objective=g2o"])),
                 ("liegraph Ceres-example configuration", "file",
                  liegraph(source, ["--init=file", "--parametrization=quaternion",
                                    "--jacobians=autodiff"])),
                 ("liegraph --objective=chordal --certify", "chordal",
                  liegraph(start, ["--objective=chordal", "--certify"]))]
    ceres = found.get("ceres2" if planar else "ceres3")
    if ceres:
        rows.append(("Ceres pose_graph_%dd example" % (2 if planar else 3), "file",
                     lambda: peers.run_ceres_example(ceres, start, work, planar, evaluate, timeout)))
    if "g2o" in found:
        rows.append(("g2o LM (lm_var_cholmod)", "file",
                     lambda: peers.run_g2o(found["g2o"], start, work, planar, evaluate, timeout)))
    gtsam = found.get("gtsam2" if planar else "gtsam3")
    if gtsam:
        if not planar:
            rows.append(("GTSAM Gauss-Newton", "chordal",
                         lambda: peers.run_gtsam(gtsam, start, "gn", True, planar, timeout)))
            rows.append(("GTSAM LM", "chordal",
                         lambda: peers.run_gtsam(gtsam, start, "lm", True, planar, timeout)))
        rows.append(("GTSAM Gauss-Newton", "file",
                     lambda: peers.run_gtsam(gtsam, start, "gn", False, planar, timeout)))
        rows.append(("GTSAM LM", "file",
                     lambda: peers.run_gtsam(gtsam, start, "lm", False, planar, timeout)))
    if "sesync" in found:
        rows.append(("SE-Sync", "chordal",
                     lambda: peers.run_sesync(found["sesync"], start, False, timeout)))
        rows.append(("SE-Sync --tight", "chordal",
                     lambda: peers.run_sesync(found["sesync"], start, True, timeout)))
    return rows


def run_graph(tools, name, source, planar, found, args):
    start = prepare(tools, name, source, args.work)
    rows = configurations(source, start, planar, found, tools, args.work, args.timeout)
    results = [{"label": label, "start": how, "walls": [], "first": None} for label, how, _ in rows]
    for run in range(args.runs):
        for (label, how, go), result in zip(rows, results):
            if result.get("error"):
                continue
            r = go()
            if "error" in r:
                result["error"] = r["error"]
                continue
            result["walls"].append(r["wall"])
            if result["first"] is None:
                result["first"] = r
        log(f"[peers] {name}: run {run + 1}/{args.runs}")
    for result in results:
        walls = result["walls"]
        if walls:
            result["wall"] = statistics.median(walls)
            result["wall_min"], result["wall_max"] = min(walls), max(walls)
    return results


def g(x, digits=10):
    return "—" if x is None else f"{x:.{digits}g}"


def graph_table(name, results):
    default = next(r for r in results if r["label"] == "liegraph default")
    lines = [f"### {name}", "",
             "| program | start | wall s (median, min–max) | / liegraph default | iterations | g2o χ² | "
             "SE-Sync objective f | certified |",
             "|---|---|---|---:|---:|---|---|---|"]
    for r in results:
        if r.get("error") and not r["walls"]:
            lines.append(f"| {r['label']} | {r['start']} | failed: {r['error']} | | | | | |")
            continue
        f = r["first"]
        ratio = r["wall"] / default["wall"] if default.get("wall") else None
        sesync_f = f.get("sesync_f") if "sesync_f" in f else f.get("chordal_final")
        certified = f.get("certified")
        lines.append(
            f"| {r['label']} | {r['start']} | {r['wall']:.3f} ({r['wall_min']:.3f}–{r['wall_max']:.3f}) | "
            f"{ratio:.2f} | {g(f.get('iterations'), 4)} | {g(f.get('g2o_chi2_final'))} | "
            f"{g(sesync_f, 12)} | {'yes' if certified else ('no' if certified is not None else '—')} |")
    return lines + [""]


def find_row(results, label, start=None):
    for r in results:
        if r["label"] == label and (start is None or r["start"] == start) and r["walls"]:
            return r
    return None


def targets(all_results):
    """The issue's targets, graph by graph."""
    lines = ["## Targets, measured in this run", "",
             "| graph | certify f − SE-Sync f (relative, tight) | certified / SE-Sync's | certify wall / SE-Sync's | "
             "planar: χ² from file vs g2o LM | wall / the fastest peer at the same χ² (within 1e-5) |",
             "|---|---|---|---:|---|---|"]
    for name, planar, results in all_results:
        cert = find_row(results, "liegraph --objective=chordal --certify")
        tight = find_row(results, "SE-Sync --tight")
        sesync = find_row(results, "SE-Sync")
        f_cell = cert_cell = time_cell = "—"
        if cert and tight and tight["first"].get("sesync_f"):
            f_ref = tight["first"]["sesync_f"]
            f_cell = f"{(cert['first']['chordal_final'] - f_ref) / f_ref:+.2e}"
        if cert and sesync:
            cert_cell = f"{'yes' if cert['first'].get('certified') else 'NO'} / " \
                        f"{'yes' if sesync['first'].get('certified') else 'no'}"
            time_cell = f"{cert['wall'] / sesync['wall']:.2f}"
        chi2_cell = "—"
        if planar:
            mine = find_row(results, "liegraph --init=file")
            theirs = find_row(results, "g2o LM (lm_var_cholmod)")
            if mine and theirs:
                a, b = mine["first"]["g2o_chi2_final"], theirs["first"]["g2o_chi2_final"]
                chi2_cell = f"{g(a, 9)} vs {g(b, 9)} ({'≤' if a <= b * (1 + 1e-9) else '>'})"
        peer_cells = []
        for label in ("liegraph default", "liegraph --objective=g2o"):
            mine = find_row(results, label)
            if not mine:
                continue
            reference = mine["first"]["g2o_chi2_final"]
            reached = [r for r in results
                       if not r["label"].startswith("liegraph") and r["walls"] and
                       r["first"].get("g2o_chi2_final") is not None and
                       r["first"]["g2o_chi2_final"] <= reference * (1 + SAME_CHI2)]
            short = label.replace("liegraph ", "")
            if reached:
                best = min(reached, key=lambda r: r["wall"])
                peer_cells.append(f"{short}: {mine['wall'] / best['wall']:.2f}× {best['label']} "
                                  f"({best['start']})")
            else:
                peer_cells.append(f"{short}: no peer reaches its χ²")
        peer_cell = "; ".join(peer_cells) or "—"
        lines.append(f"| {name} | {f_cell} | {cert_cell} | {time_cell} | {chi2_cell} | {peer_cell} |")
    return lines + [""]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser.add_argument("--build", default=os.path.join(root, "build-bench"))
    parser.add_argument("--command", default="bench/peers_benchmark.py")
    parser.add_argument("--datasets", default=os.path.join(os.path.dirname(root), "shared", "datasets"))
    parser.add_argument("--work", default="/tmp/liegraph-bench-peers")
    parser.add_argument("--out", default=os.path.join(root, "bench", "peers.md"))
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--timeout", type=float, default=600)
    parser.add_argument("--graphs", default=",".join(GRAPHS_3D + GRAPHS_2D))
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    tools = Tools(args.build, args.work, args.timeout)
    found = peers.find_peers()
    if not found:
        log("peers: no peer found (set LIEGRAPH_PEERS, see bench/peers.py); liegraph alone")
    all_results = []
    for name in args.graphs.split(","):
        source = os.path.join(args.datasets, name + ".g2o")
        if not os.path.exists(source):
            log(f"peers: {source} is not there: skipped")
            continue
        planar = is_planar(source)
        all_results.append((name, planar, run_graph(tools, name, source, planar, found, args)))
    write_atomically(os.path.join(args.work, "results.json"),
                     json.dumps([[n, p, r] for n, p, r in all_results], indent=1, default=str))
    lines = ["# liegraph and its peers, in one run", "",
             f"Command: `{args.command}` ({datetime.date.today()}), {args.runs} runs per cell, "
             "alternating cell by cell; wall time of the whole process (read, initialise, solve, write).",
             "Machine: {nproc} cores, {cpu}, kernel {kernel}, BLAS {blas_alternative}.".format(**machine_info()),
             f"Peers: {', '.join(sorted(found)) or 'none'}"
             + (f"; not found: {', '.join(peers.missing_peers(found))}" if peers.missing_peers(found) else "")
             + ". Every program on one thread (OMP_THREAD_LIMIT=1 for CHOLMOD's OpenMP regions).", "",
             "A program's g2o χ² is of the poses it ended at (evaluated by liegraph from the file it wrote; "
             "the Ceres examples print 6 significant digits, which moves their χ² in the 6th digit) or as it "
             "printed it (GTSAM's drivers). GTSAM runs with the information rescaled to g2o's convention "
             "(its driver's g2oinfo), so that it minimises the same χ²; Ceres' examples minimise their own "
             "objective (rotations weighted 4× g2o's, translation error not rotated into the measurement "
             "frame), so their χ² is not their minimum. SE-Sync's objective is that of its rounded poses "
             "(F(x̂)), certified when its verification passed; liegraph's --certify row gives the same "
             "objective of its solution.", ""]
    lines += targets(all_results)
    for name, planar, results in all_results:
        lines += graph_table(name + (" (planar)" if planar else ""), results)
    lines.append(f"{tools.runs} liegraph runs, {tools.polluted_runs} of them while a compiler ran.")
    write_atomically(args.out, "\n".join(lines) + "\n")
    log(f"peers: wrote {args.out}")


if __name__ == "__main__":
    main()
