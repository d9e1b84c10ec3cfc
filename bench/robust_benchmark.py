#!/usr/bin/env python3
"""liegraph's outlier-robustness benchmark: writes bench/robust.md and
bench/plots/robust-*.png.

Protocol (the robust-SLAM papers'): for each graph and outlier ratio r (the
fraction of the loop closures that are wrong) and seed,
  generated sphere/torus/grid   liegraph_generate --outlier_ratio=r: wrong
                                closures replace right ones; the reference is
                                the plain solve of the same graph without
                                them (--output_inliers), ATE against the
                                ground truth
  public graphs                 the plain solve S of the file is the truth;
                                liegraph_generate --input=S --add_outliers=K
                                appends K = r/(1-r) x closures wrong ones
                                (Sünderhauf & Protzel); ATE against S
and every method (--loss none/huber/cauchy, --robust gnc_tls/gnc_gm) solves
the corrupted graph: ATE after rigid alignment, precision and recall of the
edges judged outliers (robust methods), wall time of the whole process.
Ratios are to the reference of the same graph and seed, measured in the same
run (ATE) and to the plain solve (--loss=none) of the same corrupted graph
(time). Each cell reports the median over the seeds and the worst seed.
"""
import argparse
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from benchmark import Progress, Tools, fmt_duration, log, write_atomically  # noqa: E402

METHODS = {
    "none": ["--loss=none"],
    "huber": ["--loss=huber"],
    "cauchy": ["--loss=cauchy"],
    # The defaults: --gnc_start=auto (the trusted tree on 3-D graphs),
    # --inlier_scale=estimated.
    "gnc_tls": ["--robust=gnc_tls"],
    "gnc_gm": ["--robust=gnc_gm"],
    "gnc_tls_chordal": ["--robust=gnc_tls", "--gnc_start=chordal"],
    "gnc_gm_chordal": ["--robust=gnc_gm", "--gnc_start=chordal"],
    "gnc_tls_information": ["--robust=gnc_tls", "--inlier_scale=information"],
    "gnc_tls_joint": ["--robust=gnc_tls", "--gnc_start=joint_chordal"],
    "gnc_gm_joint": ["--robust=gnc_gm", "--gnc_start=joint_chordal"],
    "gnc_tls_tree": ["--robust=gnc_tls", "--gnc_start=trusted_tree"],
    "gnc_gm_tree": ["--robust=gnc_gm", "--gnc_start=trusted_tree"],
}
# Peers: GTSAM's GncOptimizer through a small driver of one's own
# (gtsam_gnc_g2o FILE tls|gm OUT [chordal]: LM inside, odometry as known
# inliers, threshold at 0.9999), given by LIEGRAPH_PEER_GTSAM_GNC.
PEER_METHODS = {"gtsam_gnc_tls": "tls", "gtsam_gnc_gm": "gm"}
GENERATED = {  # name: liegraph_generate flags
    "gen-sphere": ["--shape=sphere", "--rings=30", "--per_ring=34"],
    "gen-torus": ["--shape=torus", "--rings=50", "--per_ring=20"],
    "gen-grid": ["--shape=grid", "--poses=1000"],
}
PUBLIC = ["sphere2500", "torus3D", "parking-garage"]
RATIOS = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]


def count_loop_closures(path):
    """Edges between ids that are not consecutive, read off the file."""
    closures = 0
    with open(path) as f:
        for line in f:
            fields = line.split()
            if fields and fields[0] == "EDGE_SE3:QUAT" and abs(int(fields[1]) - int(fields[2])) != 1:
                closures += 1
    return closures


def policy_flags(args, policy):
    """liegraph_generate's flags for the wrong closures of `policy`."""
    return [f"--outlier_policy={policy}", f"--outlier_group_size={args.group_size}",
            f"--outlier_neighborhood={args.neighborhood}",
            f"--outlier_offset_translation={args.offset_translation}",
            f"--outlier_offset_rotation={args.offset_rotation}"]


class Case:
    """One (graph, policy, information scale, ratio, seed): the corrupted
    graph, its truth, and the reference solve's ATE and time."""

    def __init__(self, tools, args, graph, policy, scale, ratio, seed):
        work, datasets = args.work, args.datasets
        self.graph_name, self.policy, self.scale, self.ratio, self.seed = graph, policy, scale, ratio, seed
        tag = f"{graph}-{policy}-i{scale:g}-r{int(round(ratio * 100))}-s{seed}"
        self.path = os.path.join(work, tag + ".g2o")
        self.truth = os.path.join(work, tag + "_truth.g2o")
        scaling = [f"--information_scale={scale}"] if scale != 1 else []
        if graph in GENERATED and policy == "random" and scale == 1:
            # The benchmark's original protocol: wrong closures replace right ones.
            inliers = os.path.join(work, tag + "_inliers.g2o")
            subprocess.run([tools.generate_bin, f"--output={self.path}", f"--ground_truth={self.truth}",
                            f"--output_inliers={inliers}", f"--seed={seed}", f"--outlier_ratio={ratio}"]
                           + GENERATED[graph], check=True, stdout=subprocess.DEVNULL)
            reference = tools.solve(inliers, [f"--ground_truth={self.truth}"])
        elif graph in GENERATED:
            clean = os.path.join(work, f"{graph}-s{seed}_clean.g2o")
            if not os.path.exists(clean):
                subprocess.run([tools.generate_bin, f"--output={clean}", f"--ground_truth={self.truth}",
                                f"--seed={seed}"] + GENERATED[graph], check=True, stdout=subprocess.DEVNULL)
            else:
                subprocess.run([tools.generate_bin, f"--ground_truth={self.truth}", f"--seed={seed}"]
                               + GENERATED[graph], check=True, stdout=subprocess.DEVNULL)
            added = int(round(ratio / (1 - ratio) * count_loop_closures(clean)))
            inliers = os.path.join(work, tag + "_inliers.g2o")
            subprocess.run([tools.generate_bin, f"--input={clean}", f"--reference={self.truth}",
                            f"--add_outliers={added}", f"--seed={seed}", f"--output={self.path}",
                            f"--output_inliers={inliers}"] + policy_flags(args, policy) + scaling,
                           check=True, stdout=subprocess.DEVNULL)
            reference = tools.solve(inliers, [f"--ground_truth={self.truth}"])
        else:
            solved = os.path.join(work, graph + "_solved.g2o")
            if not os.path.exists(solved):
                source = os.path.join(datasets, graph + ".g2o")
                subprocess.run([tools.solve_bin, f"--input={source}", f"--output={solved}", "--quiet"],
                               check=True, stdout=subprocess.DEVNULL)
            closures = count_loop_closures(solved)
            added = int(round(ratio / (1 - ratio) * closures))
            subprocess.run([tools.generate_bin, f"--input={solved}", f"--reference={solved}",
                            f"--add_outliers={added}", f"--seed={seed}", f"--output={self.path}",
                            f"--ground_truth={self.truth}"] + policy_flags(args, policy) + scaling,
                           check=True, stdout=subprocess.DEVNULL)
            reference = {"ate_rmse_m": 0.0, "wall": float("nan")}
        self.reference_ate = reference.get("ate_rmse_m", float("nan"))


def edge_pairs(path):
    """(from, to) of every edge of a g2o file, in file order."""
    pairs = []
    with open(path) as f:
        for line in f:
            fields = line.split()
            if fields and fields[0].startswith("EDGE"):
                pairs.append((int(fields[1]), int(fields[2])))
    return pairs


def run_gtsam_gnc(tools, case, binary, kind):
    """GTSAM's GncOptimizer (LM, odometry as known inliers, chordal start in
    3-D) through the gtsam_gnc_g2o driver; its poses evaluated by liegraph
    against the truth, its rejected edges against the truth's edges."""
    out = os.path.join(tools.work, "gnc_peer_out.g2o")
    planar = False
    with open(case.path) as f:
        planar = "SE2" in f.readline()
    command = [binary, case.path, kind, out] + ([] if planar else ["chordal"])
    start = time.perf_counter()
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=tools.timeout,
                              env=dict(os.environ, OMP_THREAD_LIMIT="1"))
    except subprocess.TimeoutExpired:
        return {"error": f"timeout after {tools.timeout:.0f} s"}
    wall = time.perf_counter() - start
    if done.returncode != 0 or not os.path.exists(out):
        return {"error": (done.stderr.strip().splitlines() or [f"exit {done.returncode}"])[-1][:200]}
    rejected = set()
    for line in done.stdout.splitlines():
        if line.startswith("outliers ="):
            rejected = {int(x) for x in line.split("=", 1)[1].split()}
    evaluated = tools.solve(out, ["--init=file", "--max_iterations=0", f"--ground_truth={case.truth}"])
    truth = set(edge_pairs(case.truth)) | {(b, a) for a, b in edge_pairs(case.truth)}
    wrong = {e for e, pair in enumerate(edge_pairs(case.path)) if pair not in truth}
    found = len(rejected & wrong)
    return {
        "ate": evaluated.get("ate_rmse_m", float("nan")),
        "wall": wall,
        "usable": True,
        "outliers": len(rejected),
        "precision": found / len(rejected) if rejected else (1.0 if not wrong else None),
        "recall": found / len(wrong) if wrong else None,
        "true_outliers": len(wrong),
    }


def run_cell(tools, case, method):
    if method in PEER_METHODS:
        binary = os.environ.get("LIEGRAPH_PEER_GTSAM_GNC", "")
        if not os.access(binary, os.X_OK):
            return {"error": "no GTSAM GNC driver (LIEGRAPH_PEER_GTSAM_GNC)"}
        return run_gtsam_gnc(tools, case, binary, PEER_METHODS[method])
    r = tools.solve(case.path, METHODS[method] + [f"--ground_truth={case.truth}"])
    if "error" in r:
        return {"error": r["error"]}
    out = {
        "ate": r.get("ate_rmse_m", float("nan")),
        "wall": r["wall"],
        "usable": r.get("usable", False),
        "outliers": r.get("outliers"),
        "precision": r.get("outlier_precision"),
        "recall": r.get("outlier_recall"),
        "true_outliers": r.get("true_outliers"),
        "gnc_solves": r.get("gnc_solves"),
        "start_gnc_iterations": r.get("start_gnc_iterations"),
    }
    return out


def measure(args, tools):
    graphs = [g for g in args.graphs if g in GENERATED or os.path.exists(os.path.join(args.datasets, g + ".g2o"))]
    cells = [(g, p, k, r, s) for g in graphs for p in args.policies for k in args.information_scales
             for r in args.ratios for s in range(1, args.seeds + 1)]
    weights = [(3.0 if g in PUBLIC else 1.0) for g, _, _, _, _ in cells]
    progress = Progress("robust", weights)
    results = []
    for graph, policy, scale, ratio, seed in cells:
        case = Case(tools, args, graph, policy, scale, ratio, seed)
        row = {"graph": graph, "policy": policy, "information_scale": scale, "ratio": ratio, "seed": seed,
               "reference_ate": case.reference_ate, "methods": {}}
        for method in args.methods:
            # The non-robust baselines are slow on corrupted graphs and their
            # answer is no news: fewer seeds for them (--method_seeds).
            if seed > args.seeds_of[method]:
                continue
            row["methods"][method] = run_cell(tools, case, method)
        results.append(row)
        progress.step(f"{graph} {policy} info x{scale:g} r={ratio:.2f} seed {seed}")
    return results


def median(values):
    values = [v for v in values if v is not None and v == v]
    return statistics.median(values) if values else float("nan")


def worst(values, high_is_bad=True):
    values = [v for v in values if v is not None and v == v]
    if not values:
        return float("nan")
    return max(values) if high_is_bad else min(values)


def variant_of(row):
    """The table a row belongs to: its graph, and its policy and information
    scale where they are not the original protocol's."""
    name = row["graph"]
    policy, scale = row.get("policy", "random"), row.get("information_scale", 1)
    if policy != "random":
        name += f", {policy}"
    if scale != 1:
        name += f", information x{scale:g}"
    return name


def summarise(results, methods):
    """Per (graph, ratio, method): medians and worst seeds."""
    table = {}
    for row in results:
        for method, r in row["methods"].items():
            key = (variant_of(row), row["ratio"], method)
            entry = table.setdefault(key, {"ate_ratio": [], "ate": [], "precision": [], "recall": [],
                                           "time_ratio": [], "wall": [], "errors": 0})
            if "error" in r:
                entry["errors"] += 1
                continue
            plain = row["methods"].get("none", {})
            reference = row["reference_ate"]
            entry["ate"].append(r["ate"])
            if reference and reference > 0:
                entry["ate_ratio"].append(r["ate"] / reference)
            if r["precision"] is not None:
                entry["precision"].append(r["precision"])
                entry["recall"].append(r["recall"])
            entry["wall"].append(r["wall"])
            if plain.get("wall"):
                entry["time_ratio"].append(r["wall"] / plain["wall"])
    return table


def seeds_of(args):
    """Seeds per method: --seeds, --baseline_seeds for huber and cauchy,
    and --method_seeds (method=count,...) over both."""
    out = {m: (args.baseline_seeds if m in ("huber", "cauchy") else args.seeds) for m in args.methods}
    for item in filter(None, args.method_seeds.split(",")):
        method, _, count = item.partition("=")
        if method not in out or not count.isdigit():
            raise SystemExit(f"robust benchmark: --method_seeds: bad item '{item}' (method=count, method in --methods)")
        out[method] = min(int(count), args.seeds)
    return out


def fewer_seeds(args):
    fewer = {}
    for m, n in args.seeds_of.items():
        if n < args.seeds:
            fewer.setdefault(n, []).append(m)
    return "; ".join(f"{n} for {' and '.join(ms)}" for n, ms in sorted(fewer.items())) or "every method"


def render(args, results, elapsed):
    table = summarise(results, args.methods)
    graphs = []
    for row in results:
        if variant_of(row) not in graphs:
            graphs.append(variant_of(row))
    lines = [
        "# Outlier robustness",
        "",
        f"Generated by `{args.command}` on {datetime.date.today().isoformat()} "
        f"({platform.machine()}, {os.cpu_count()} cores) in {fmt_duration(elapsed)}; "
        f"{args.seeds} seeds per cell ({fewer_seeds(args)}).",
        "",
        __doc__.split("\n\n", 1)[1].strip(),
        "",
    ]
    notes = os.path.join(os.path.dirname(os.path.abspath(__file__)), "robust_analysis.md")
    if os.path.exists(notes):
        with open(notes) as f:
            lines += [f.read().strip(), ""]
    for graph in graphs:
        public = graph.split(",")[0] in PUBLIC
        lines += [f"## {graph}", ""]
        ate_header = "ATE vs the outlier-free solve, m (median / worst)" if public else \
            "ATE / outlier-free ATE (median / worst)"
        lines += [f"| ratio | method | {ate_header} | precision (median / worst) | recall (median / worst) | "
                  "wall s (median) | time / plain |", "|---:|---|---:|---:|---:|---:|---:|"]
        for ratio in args.ratios:
            for method in args.methods:
                e = table.get((graph, ratio, method))
                if not e:
                    continue
                ate_values = e["ate"] if public else e["ate_ratio"]
                ate = f"{median(ate_values):.4g} / {worst(ate_values):.4g}" if ate_values else "—"
                if e["precision"]:
                    precision = f"{median(e['precision']):.4f} / {worst(e['precision'], False):.4f}"
                    recall = f"{median(e['recall']):.4f} / {worst(e['recall'], False):.4f}"
                else:
                    precision = recall = "—"
                errors = f" ({e['errors']} failed)" if e["errors"] else ""
                lines.append(f"| {int(round(ratio * 100))} % | {method}{errors} | {ate} | {precision} | {recall} | "
                             f"{median(e['wall']):.2f} | {median(e['time_ratio']):.2f} |")
        lines.append("")
    return "\n".join(lines) + "\n", table


def plot(table, graphs, ratios, methods, out_dir):
    try:
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
        import plot_style
    except ImportError:
        log("robust: matplotlib missing, no plots")
        return []
    plot_style.apply()
    made = []
    for graph in graphs:
        public = graph.split(",")[0] in PUBLIC
        # Only the robust methods classify edges: without one, the recall and
        # precision panels would be empty, so the figure has the ATE alone.
        classifies = any((table.get((graph, r, m)) or {}).get("recall") for r in ratios for m in methods)
        if classifies:
            fig, axes = plot_style.figure(1, 3, height_per_row=3.2)
        else:
            fig, axis = plot_style.figure(1, 1, height_per_row=3.2, width=plot_style.PAGE_WIDTH / 2)
            axes = [axis]
        for method in methods:
            xs, ates, recalls, precisions = [], [], [], []
            for ratio in ratios:
                e = table.get((graph, ratio, method))
                if not e:
                    continue
                values = e["ate"] if public else e["ate_ratio"]
                if not values:
                    continue
                xs.append(100 * ratio)
                ates.append(median(values))
                recalls.append(median(e["recall"]) if e["recall"] else None)
                precisions.append(median(e["precision"]) if e.get("precision") and ratio > 0 else None)
            color, marker = plot_style.METHOD_STYLES.get(method, ("black", "x"))
            axes[0].plot(xs, ates, color=color, marker=marker, ms=4, label=method)
            for axis, values in zip(axes[1:], (recalls, precisions)):
                if any(v is not None for v in values):
                    axis.plot([x for x, v in zip(xs, values) if v is not None],
                              [v for v in values if v is not None], color=color, marker=marker, ms=4)
        axes[0].set_yscale("log")
        axes[0].set_xlabel("wrong closures (% of closures)")
        axes[0].set_ylabel("ATE vs outlier-free solve (m)" if public else "ATE / outlier-free ATE")
        if classifies:
            axes[1].set_xlabel("wrong closures (% of closures)")
            axes[1].set_ylabel("recall of the wrong closures")
            axes[1].set_ylim(0, 1.05)
            # At 0 % every rejection is wrong, so precision is 0 or undefined
            # there: the panel leaves that ratio out.
            axes[2].set_xlabel("wrong closures (% of closures)")
            axes[2].set_ylabel("precision of the rejections")
            axes[2].set_ylim(0, 1.05)
            axes[2].set_xlim(axes[0].get_xlim())
        fig.suptitle(f"{graph}: median over the seeds")
        handles, labels = axes[0].get_legend_handles_labels()
        plot_style.legend_below(fig, handles, labels, columns=len(labels))
        name = "robust-" + graph.replace(", ", "-").replace(" ", "") + ".png"
        plot_style.save(fig, os.path.join(out_dir, name), tight=False)
        made.append(name)
    return made


def graphs_of(results):
    graphs = []
    for row in results:
        if variant_of(row) not in graphs:
            graphs.append(variant_of(row))
    return graphs


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default=os.path.join(root, "build-bench"))
    parser.add_argument("--datasets", default=os.path.join(root, "..", "shared", "datasets"))
    parser.add_argument("--work", default="/tmp/liegraph-bench-robust")
    parser.add_argument("--out", default=os.path.join(root, "bench", "robust.md"))
    parser.add_argument("--plots", default=os.path.join(root, "bench", "plots"))
    parser.add_argument("--graphs", default=",".join(list(GENERATED) + PUBLIC))
    parser.add_argument("--ratios", default=",".join(str(r) for r in RATIOS))
    parser.add_argument("--methods", default=",".join(METHODS),
                        help="liegraph's methods, and gtsam_gnc_tls / gtsam_gnc_gm (GTSAM's GncOptimizer, "
                             "through LIEGRAPH_PEER_GTSAM_GNC)")
    parser.add_argument("--policies", default="random",
                        help="wrong-closure policies (random, local, random_grouped, local_grouped)")
    parser.add_argument("--information_scales", default="1",
                        help="factors every information matrix is multiplied by (liegraph_generate "
                             "--information_scale)")
    parser.add_argument("--group_size", type=int, default=10)
    parser.add_argument("--neighborhood", type=int, default=20)
    parser.add_argument("--offset_translation", type=float, default=3.0)
    parser.add_argument("--offset_rotation", type=float, default=0.35)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--baseline_seeds", type=int, default=3)
    parser.add_argument("--method_seeds", default="",
                        help="fewer seeds for some methods: method=count,... (the time ratio of a "
                             "seed needs that seed's plain solve, method none)")
    parser.add_argument("--timeout", type=float, default=600)
    parser.add_argument("--command", default="scripts/benchmark-robust.sh")
    parser.add_argument("--plots_only", action="store_true",
                        help="redraw the plots from --work/robust_results.json (the report is left alone)")
    args = parser.parse_args()
    args.graphs = args.graphs.split(",")
    args.ratios = [float(r) for r in args.ratios.split(",")]
    args.methods = args.methods.split(",")
    args.policies = args.policies.split(",")
    args.information_scales = [float(k) for k in args.information_scales.split(",")]
    args.seeds_of = seeds_of(args)
    os.makedirs(args.work, exist_ok=True)
    os.makedirs(args.plots, exist_ok=True)
    results_path = os.path.join(args.work, "robust_results.json")
    if args.plots_only:
        with open(results_path) as f:
            results = json.load(f)
        _, table = render(args, results, 0)
        plot(table, graphs_of(results), args.ratios, args.methods, args.plots)
        return
    tools = Tools(args.build, args.work, args.timeout)
    start = time.monotonic()
    results = measure(args, tools)
    write_atomically(results_path, json.dumps(results, indent=1))
    text, table = render(args, results, time.monotonic() - start)
    plots = plot(table, graphs_of(results), args.ratios, args.methods, args.plots)
    text += "\n" + "\n".join(f"![{p}](plots/{p})" for p in plots) + "\n"
    write_atomically(args.out, text)
    log(f"robust: wrote {args.out} ({tools.runs} runs, {tools.polluted_runs} while a compiler ran)")


if __name__ == "__main__":
    main()
