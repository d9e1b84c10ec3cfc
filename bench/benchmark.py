#!/usr/bin/env python3
"""liegraph end-to-end benchmark: drives liegraph_solve / liegraph_generate,
collects their JSON summaries and writes bench/report.md with plots.

Sections (all by default, or a subset with --sections):
  levers        where the time goes: one lever at a time on sphere2500,
                torus3D and parking-garage (default objective)
  matrix        parametrization x jacobians x init per dataset, one table per
                objective (se3log, g2o), ratios to the Ceres-example baseline
  basin         success rate against the rotation noise of the odometry
  scale         generated grids of growing size: time, iterations, memory
  trajectories  x-y projections before and after for sphere2500 and a torus

Every number in the report comes from runs of this invocation; raw results
are kept in --work (results.json) so that --report_only can re-render.
Progress (one line per finished cell, with an ETA) goes to stderr.
"""
import argparse
import datetime
import json
import math
import os
import platform
import shlex
import statistics
import subprocess
import sys
import time

PARAMETRIZATIONS = ["se3", "se3_left", "so3xr3", "quaternion"]
JACOBIANS = ["analytic", "autodiff"]
INITS = ["file", "chordal"]
OBJECTIVES = ["se3log", "g2o"]
# The Ceres pose_graph_3d example: start from the file, quaternion blocks,
# automatic differentiation; everything else as liegraph_solve's defaults.
BASELINE = {"init": "file", "parametrization": "quaternion", "jacobians": "autodiff"}
# Ceres' own initial trust-region radius (the example keeps Ceres' defaults):
# pinned so that the baseline does not move with liegraph's default (1e8).
BASELINE_EXTRA = ["--initial_trust_region_radius=1e4"]
DEFAULT = {"init": "chordal", "parametrization": "se3", "jacobians": "analytic"}
# Peers' wall times from file on this machine class (seconds), for the record.
PEERS = {
    "sphere2500": ("GTSAM Gauss-Newton", 0.52, "Ceres' example 1.6 s"),
    "torus3D": ("SE-Sync", 2.1, "the others 13-18 s, in local minima"),
    "parking-garage": ("GTSAM", 0.18, "Ceres' example 0.8 s"),
}
LEVER_DATASETS = ["sphere2500", "torus3D", "parking-garage"]
# A cost is "the same minimum" when within this relative distance.
SAME_COST_RELATIVE = 1e-6
COMPILERS = {"cc1plus", "cc1", "clang", "clang++", "ld", "collect2", "lto1"}
OPENBLAS = "/usr/lib/x86_64-linux-gnu/openblas-serial/libblas.so.3"
ATLAS = "/usr/lib/x86_64-linux-gnu/atlas/libblas.so.3"
REFERENCE_BLAS = "/usr/lib/x86_64-linux-gnu/blas/libblas.so.3"


def log(message):
    sys.stderr.write(message + "\n")
    sys.stderr.flush()


def compilers_running():
    """Names of compiler processes running now (timings are polluted then)."""
    found = set()
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/comm") as f:
                name = f.read().strip()
        except OSError:
            continue
        if name in COMPILERS:
            found.add(name)
    return sorted(found)


def write_atomically(path, text):
    """Writes text to path + ".tmp", then renames it over path: a report or
    a graph is either the old one or the whole new one."""
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def fmt_duration(seconds):
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


class Progress:
    """A line per finished cell on stderr: counts, elapsed time and an ETA
    from the work (estimated cost units) done so far."""

    def __init__(self, section, weights):
        self.section = section
        self.weights = weights
        self.total = sum(weights)
        self.done = 0
        self.done_weight = 0.0
        self.start = time.monotonic()

    def step(self, label):
        self.done_weight += self.weights[self.done] if self.done < len(self.weights) else 0
        self.done += 1
        elapsed = time.monotonic() - self.start
        remaining = self.total - self.done_weight
        eta = elapsed / self.done_weight * remaining if self.done_weight > 0 else float("nan")
        log(f"[{self.section} {self.done}/{len(self.weights)}] {label}  "
            f"elapsed {fmt_duration(elapsed)}, ETA {fmt_duration(eta) if eta == eta else '?'}")


class Tools:
    def __init__(self, build, work, timeout):
        self.solve_bin = os.path.join(build, "solver", "liegraph_solve")
        self.generate_bin = os.path.join(build, "datasets", "liegraph_generate")
        for tool in (self.solve_bin, self.generate_bin):
            if not os.access(tool, os.X_OK):
                raise SystemExit(f"benchmark: {tool} is missing: build it first (scripts/benchmark.sh does)")
        self.work = work
        self.timeout = timeout
        self.counter = 0
        self.polluted_runs = 0
        self.runs = 0

    def generate(self, name, args):
        """Writes work/NAME.g2o and work/NAME_truth.g2o once; returns both paths."""
        graph = os.path.join(self.work, name + ".g2o")
        truth = os.path.join(self.work, name + "_truth.g2o")
        if not (os.path.exists(graph) and os.path.exists(truth)):
            subprocess.run([self.generate_bin, f"--output={graph}", f"--ground_truth={truth}"] + args,
                           check=True, stdout=subprocess.DEVNULL)
        return graph, truth

    def solve(self, graph, flags, env=None, keep=None):
        """One liegraph_solve process. Returns its JSON summary plus 'wall'
        (seconds around the process) and 'exit', or {'error': ...}."""
        self.counter += 1
        summary = os.path.join(self.work, f"run{self.counter % 8}.json")
        if os.path.exists(summary):
            os.remove(summary)
        command = [self.solve_bin, f"--input={graph}", f"--summary_json={summary}", "--quiet"] + list(flags)
        if keep:
            command += [f"--output_tum={keep}"]
        run_env = dict(os.environ)
        if env:
            run_env.update(env)
        if compilers_running():
            self.polluted_runs += 1
        self.runs += 1
        start = time.perf_counter()
        try:
            done = subprocess.run(command, env=run_env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                  text=True, timeout=self.timeout)
        except subprocess.TimeoutExpired:
            return {"error": f"timeout after {self.timeout:.0f} s", "wall": float(self.timeout)}
        wall = time.perf_counter() - start
        if done.returncode not in (0, 1) or not os.path.exists(summary):
            lines = [l for l in done.stderr.splitlines() if not l.startswith("warning:")]
            return {"error": (lines[-1] if lines else f"exit {done.returncode}")[:200], "wall": wall}
        with open(summary) as f:
            result = json.load(f)
        result["wall"] = wall
        result["exit"] = done.returncode
        return result


def cell(tools, graph, flags, runs, budget, env=None):
    """The median of up to `runs` runs (fewer once `budget` seconds are
    spent; at least one): wall, init, solve and the split of the run with
    the median wall time. Deterministic outputs come from that run."""
    results = []
    spent = 0.0
    for _ in range(runs):
        r = tools.solve(graph, flags, env)
        if "error" in r:
            return {"error": r["error"], "runs": len(results) + 1, "flags": flags}
        results.append(r)
        spent += r["wall"]
        if spent > budget:
            break
    walls = sorted(r["wall"] for r in results)
    median_wall = statistics.median(walls)
    chosen = min(results, key=lambda r: abs(r["wall"] - median_wall))
    out = {k: chosen[k] for k in chosen}
    out["wall"] = median_wall
    out["wall_min"] = walls[0]
    out["wall_max"] = walls[-1]
    for key in ("solve_seconds", "init_seconds", "evaluation_seconds", "linear_solver_seconds"):
        out[key] = statistics.median(r[key] for r in results)
    out["init_plus_solve"] = statistics.median(r["init_seconds"] + r["solve_seconds"] for r in results)
    out["runs"] = len(results)
    out["flags"] = flags
    return out


def config_flags(objective, parametrization, jacobians, init):
    return [f"--objective={objective}", f"--parametrization={parametrization}",
            f"--jacobians={jacobians}", f"--init={init}"]


def slim(result):
    """A result without its bulky fields (the trace is kept separately)."""
    return {k: v for k, v in result.items() if k != "trace"}


# --------------------------------------------------------------------------
# Datasets


def is_planar(path):
    """Whether the g2o file's first vertex or edge line is planar (SE2)."""
    with open(path, errors="replace") as f:
        for line in f:
            tag = line.split(maxsplit=1)[0] if line.strip() else ""
            if tag.startswith(("VERTEX_SE2", "EDGE_SE2")):
                return True
            if tag.startswith(("VERTEX_SE3", "EDGE_SE3")):
                return False
    return False


def find_datasets(directory, generated_sizes, tools):
    """[(name, path, truth or None, kind)] for every public 3-D graph present
    and the generated sphere / torus / grid. Planar graphs are
    bench/planar_benchmark.py's."""
    out = []
    if os.path.isdir(directory):
        for entry in sorted(os.listdir(directory), key=str.lower):
            path = os.path.join(directory, entry)
            if entry.endswith((".g2o", ".txt")) and not is_planar(path):
                out.append((os.path.splitext(entry)[0], path, None, "public"))
    else:
        log(f"benchmark: {directory} is absent: public graphs skipped")
    for shape, extra in generated_sizes:
        name = f"gen-{shape}"
        graph, truth = tools.generate(name, [f"--shape={shape}", "--seed=1"] + extra)
        out.append((name, graph, truth, "generated"))
    return out


def edges_of(path):
    n = 0
    with open(path) as f:
        for line in f:
            if line.startswith("EDGE"):
                n += 1
    return n


# --------------------------------------------------------------------------
# Sections


def run_matrix(tools, datasets, args):
    cells = []
    for name, path, truth, kind in datasets:
        for objective in OBJECTIVES:
            for p in PARAMETRIZATIONS:
                for j in JACOBIANS:
                    for init in INITS:
                        cells.append((name, path, truth, objective, p, j, init))
    weights = [edges_of(c[1]) * (4 if c[6] == "file" else 1) * args.runs + 100 for c in cells]
    progress = Progress("matrix", weights)
    out = []
    for name, path, truth, objective, p, j, init in cells:
        flags = config_flags(objective, p, j, init)
        if (p, j, init) == (BASELINE["parametrization"], BASELINE["jacobians"], BASELINE["init"]):
            flags += BASELINE_EXTRA
        if truth:
            flags.append(f"--ground_truth={truth}")
        r = cell(tools, path, flags, args.runs, args.cell_budget)
        row = dict(r, input=r.get("dataset"))
        row.update(dataset=name, objective=objective, parametrization=p, jacobians=j, init=init)
        out.append(row)
        status = r.get("error") or f"{r['wall']:.3f} s x{r['runs']}, {r['iterations']} it, {r['termination']}"
        progress.step(f"{name} {objective} {p}/{j}/{init}: {status}")
    return out


def lever_variants():
    """(name, flags added to the default configuration, environment)."""
    return [
        ("default (se3, analytic, chordal init, LM, radius 1e8, 1 OpenMP thread, OpenBLAS, linear solver auto, huge pages)", [], None),
        ("Ceres-example configuration (quaternion, autodiff, init file, radius 1e4)",
         ["--init=file", "--parametrization=quaternion", "--jacobians=autodiff"] + BASELINE_EXTRA, None),
        ("Ceres-example flags with liegraph's radius 1e8",
         ["--init=file", "--parametrization=quaternion", "--jacobians=autodiff"], None),
        ("init file instead of chordal", ["--init=file"], None),
        ("init odometry", ["--init=odometry"], None),
        ("LM, initial radius 1e4 (Ceres' default, the old default)", ["--initial_trust_region_radius=1e4"], None),
        ("LM, initial radius 1e6", ["--initial_trust_region_radius=1e6"], None),
        ("LM, initial radius 1e12", ["--initial_trust_region_radius=1e12"], None),
        ("dogleg, radius 1e4", ["--trust_region=dogleg", "--initial_trust_region_radius=1e4"], None),
        ("dogleg, radius 1e8", ["--trust_region=dogleg"], None),
        ("function tolerance 1e-6 (Ceres' default)", ["--function_tolerance=1e-6"], None),
        ("function tolerance 1e-8", ["--function_tolerance=1e-8"], None),
        ("1 Ceres thread", ["--num_threads=1"], None),
        ("Eigen sparse Cholesky", ["--sparse_library=eigen_sparse"], None),
        ("CGNR (conjugate gradients, Jacobi)", ["--linear_solver=cgnr"], None),
        ("CXSparse Cholesky", ["--sparse_library=cx_sparse"], None),
        ("CHOLMOD's own OpenMP threads (--openmp_threads=0, the old behaviour)", ["--openmp_threads=0"], None),
        ("OMP_NUM_THREADS=1 with --openmp_threads=0", ["--openmp_threads=0"], {"OMP_NUM_THREADS": "1"}),
        ("BLAS: ATLAS preloaded (what Debian's Ceres links; the old behaviour)", [], {"LD_PRELOAD": ATLAS}),
        ("BLAS: reference preloaded", [], {"LD_PRELOAD": REFERENCE_BLAS}),
        ("heap: keep freed memory, no huge pages (--heap=keep)", ["--heap=keep"], None),
        ("heap: glibc's malloc defaults (--heap=glibc, the old behaviour)", ["--heap=glibc"], None),
        ("CHOLMOD's OpenMP through dynamic adjustment (--openmp_threads=2)", ["--openmp_threads=2"], None),
    ]


def run_levers(tools, datasets, args):
    by_name = {d[0]: d for d in datasets}
    variants = [v for v in lever_variants() if not v[2] or "LD_PRELOAD" not in v[2]
                or os.path.exists(v[2]["LD_PRELOAD"])]
    cells = [(d, v) for d in LEVER_DATASETS if d in by_name for v in variants]
    progress = Progress("levers", [edges_of(by_name[d][1]) for d, _ in cells])
    out = []
    for d, (label, flags, env) in cells:
        r = cell(tools, by_name[d][1], flags, args.runs, args.cell_budget, env)
        row = dict(r, input=r.get("dataset"))
        row.update(dataset=d, variant=label, env=env or {})
        out.append(row)
        status = r.get("error") or f"{r['wall']:.3f} s, {r['iterations']} it, chi2 {r['g2o_chi2_final']:.6g}"
        progress.step(f"{d} {label}: {status}")
    return out


def compose_truth_start(noisy, truth, out_path):
    """noisy's edges (and FIX lines) with truth's vertices."""
    with open(truth) as f:
        vertices = [l for l in f if l.startswith("VERTEX")]
    with open(noisy) as f:
        others = [l for l in f if not l.startswith("VERTEX")]
    write_atomically(out_path, "".join(vertices + others))


def basin_levels(text):
    return [math.pi if x.strip() == "pi" else float(x) for x in text.split(",")]


def run_basin(tools, args):
    levels = basin_levels(args.basin_levels)
    graph_flags = shlex.split(args.basin_graph)
    # Analytic Jacobians for every parametrization, plus the quaternion with
    # automatic differentiation (the Ceres example's), plus the chordal start.
    lines = ([(p, "analytic", "file") for p in PARAMETRIZATIONS] + [("quaternion", "autodiff", "file")] +
             [("se3", "analytic", "chordal")])
    cells = [(s, seed) for s in levels for seed in range(1, args.basin_seeds + 1)]
    progress = Progress("basin", [1] * len(cells))
    iterations = [f"--max_iterations={args.basin_max_iterations}"]
    out = {"levels": levels, "seeds": args.basin_seeds, "graph": args.basin_graph,
           "max_iterations": args.basin_max_iterations, "lines": ["/".join(line) for line in lines], "runs": []}
    for sigma, seed in cells:
        name = f"basin-{sigma:.4f}-{seed}"
        noisy, truth = tools.generate(name, graph_flags + [f"--seed={seed}", f"--rotation_sigma={sigma}"])
        start = os.path.join(tools.work, name + "_start.g2o")
        compose_truth_start(noisy, truth, start)
        ref = tools.solve(start, ["--init=file"] + iterations)
        entry = {"sigma": sigma, "seed": seed, "reference": ref.get("final_cost"), "results": {}}
        if "error" in ref:
            entry["error"] = ref["error"]
        for p, j, init in lines:
            r = tools.solve(noisy, [f"--parametrization={p}", f"--jacobians={j}", f"--init={init}"] + iterations)
            entry["results"][f"{p}/{j}/{init}"] = {k: r.get(k) for k in (
                "final_cost", "iterations", "termination", "usable", "error", "rotation_rmse_deg")}
        for path in (noisy, truth, start):
            os.remove(path)
        out["runs"].append(entry)
        progress.step(f"sigma {sigma:.3f} seed {seed}: reference cost {entry['reference']}")
    return out


def basin_success(entry, line):
    r = entry["results"][line]
    ref = entry["reference"]
    if ref is None or r.get("final_cost") is None or r.get("error") or not r.get("usable"):
        return False
    return r["final_cost"] <= ref * (1 + SAME_COST_RELATIVE) + 1e-12


SCALE_CONFIGS = [("default (linear solver auto)", []),
                 ("sparse Cholesky", ["--linear_solver=sparse_normal_cholesky"]),
                 ("cgnr, function tolerance 1e-10", ["--linear_solver=cgnr", "--function_tolerance=1e-10"])]


def run_scale(tools, args):
    """Each configuration on grids of growing size; a size whose wall time
    predicted from the smaller ones (fitted exponent, at least 1) exceeds
    --scale_limit is skipped and the prediction recorded."""
    sizes = [int(x) for x in args.scale_poses.split(",")]
    progress = Progress("scale", [n for n in sizes for _ in SCALE_CONFIGS])
    rows = {name: [] for name, _ in SCALE_CONFIGS}
    out = []
    for n in sizes:
        graph, truth = tools.generate(f"scale-grid-{n}", ["--shape=grid", f"--poses={n}", "--seed=1"])
        edges = edges_of(graph)
        for name, flags in SCALE_CONFIGS:
            done = [r for r in rows[name] if "error" not in r and "skipped" not in r]
            predicted = None
            if done:
                exponent = max(1.0, fit_exponent([r["edges"] for r in done], [r["wall"] for r in done])
                               if len(done) >= 2 else 2.0)
                predicted = done[-1]["wall"] * (edges / done[-1]["edges"]) ** exponent
            if predicted is not None and predicted > args.scale_limit:
                row = {"poses": n, "edges": edges, "config": name,
                       "skipped": f"predicted {predicted:.0f} s > --scale_limit={args.scale_limit:.0f} s"}
            else:
                runs = args.runs if n <= 10000 else 1
                r = cell(tools, graph, flags, runs, args.cell_budget)
                row = dict(slim(r), input=r.get("dataset"))
                row.update(poses=n, config=name)
            rows[name].append(row)
            out.append(row)
            status = row.get("skipped") or row.get("error") or (
                f"{row['wall']:.2f} s, {row['iterations']} it, {row['peak_rss_mb']:.0f} MB, {row['termination']}")
            progress.step(f"grid {n} {name}: {status}")
        for path in (graph, truth):
            os.remove(path)
    return out


def read_tum(path):
    xs, ys = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 4 and not line.startswith("#"):
                xs.append(float(parts[1]))
                ys.append(float(parts[2]))
    return xs, ys


def run_trajectories(tools, datasets):
    by_name = {d[0]: d for d in datasets}
    out = {}
    for name in ("sphere2500", "gen-torus"):
        if name not in by_name:
            log(f"benchmark: {name} absent: its trajectory plot is skipped")
            continue
        path = by_name[name][1]
        out[name] = {}
        for label, flags in (("start (file)", ["--init=file", "--max_iterations=0"]),
                             ("start (chordal)", ["--init=chordal", "--max_iterations=0"]),
                             ("solved (default)", [])):
            tum = os.path.join(tools.work, "trajectory.tum")
            r = tools.solve(path, flags, keep=tum)
            if "error" in r:
                continue
            out[name][label] = {"xy": read_tum(tum), "g2o_chi2": r["g2o_chi2_final"]}
            os.remove(tum)
        log(f"[trajectories] {name} done")
    return out


# --------------------------------------------------------------------------
# Report


def machine_info():
    model = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    blas = "unknown"
    try:
        blas = os.path.realpath("/usr/lib/x86_64-linux-gnu/libblas.so.3")
    except OSError:
        pass
    return {"nproc": os.cpu_count(), "cpu": model, "date": datetime.datetime.now().astimezone().isoformat(
        timespec="seconds"), "kernel": platform.release(), "blas_alternative": blas,
        "python": platform.python_version()}


def g(x, digits=6):
    if x is None:
        return "–"
    if isinstance(x, float) and not math.isfinite(x):
        return "nan"
    return f"{x:.{digits}g}"


def split_text(r):
    other = max(0.0, r["solve_seconds"] - r["evaluation_seconds"] - r["linear_solver_seconds"])
    return f"{r['evaluation_seconds']:.3f} / {r['linear_solver_seconds']:.3f} / {other:.3f}"


def same_or_lower(chi2, reference):
    return chi2 <= reference * (1 + SAME_COST_RELATIVE) + 1e-12


def find(rows, **keys):
    for r in rows:
        if all(r.get(k) == v for k, v in keys.items()):
            return r
    return None


def targets_section(results):
    matrix = results.get("matrix") or []
    lines = ["## Targets", ""]
    if not matrix:
        return lines + ["(the matrix section was not run)", ""]
    lines += ["Default = `liegraph_solve` with no configuration flags (se3, analytic, chordal init, "
              "se3log objective); Ceres example = `--init=file --parametrization=quaternion "
              "--jacobians=autodiff --initial_trust_region_radius=1e4` (Ceres' own radius, the default "
              "before this change; the example keeps Ceres' defaults). Wall = median time around the whole process (read, "
              "initialise, solve, metrics, write the JSON).", "",
              "| dataset | default wall s | init + solve s (JSON) | Ceres example wall s | default / example "
              "(target ≤ 0.5) | g2o χ² default | g2o χ² example | peer | default / peer |",
              "|---|---:|---:|---:|---:|---:|---:|---|---:|"]
    for d in LEVER_DATASETS:
        default = find(matrix, dataset=d, objective="se3log", **DEFAULT)
        base = find(matrix, dataset=d, objective="se3log", **BASELINE)
        if not default or not base or "error" in default or "error" in base:
            lines.append(f"| {d} | (absent or failed) | | | | | | | |")
            continue
        ratio = default["wall"] / base["wall"]
        chi_ok = same_or_lower(default["g2o_chi2_final"], base["g2o_chi2_final"])
        verdict = ("met" if ratio <= 0.5 else f"missed by {ratio / 0.5:.2f}×") + ("" if chi_ok else ", χ² higher")
        peer, peer_s, note = PEERS[d]
        pr = default["wall"] / peer_s
        peer_verdict = "met" if pr <= 1 else "missed by %.2f×" % pr
        lines.append(
            f"| {d} | {default['wall']:.3f} | {default['init_seconds'] + default['solve_seconds']:.3f} | "
            f"{base['wall']:.3f} | {ratio:.2f} ({verdict}) | {g(default['g2o_chi2_final'], 9)} | "
            f"{g(base['g2o_chi2_final'], 9)} | {peer} {peer_s} s ({note}) | "
            f"{pr:.2f} ({peer_verdict}) |")
    scale = results.get("scale") or []
    lines.append("")
    for r in [r for r in scale if r["poses"] >= 100000]:
        config = r.get("config", "default")
        if "error" in r or "skipped" in r:
            lines.append(f"- 100k-pose grid, {config}: **missed** ({r.get('error') or r.get('skipped')}).")
        else:
            time_verdict = "met" if r["wall"] < 60 else "missed by %.2f×" % (r["wall"] / 60)
            memory_verdict = "met" if r["peak_rss_mb"] < 4096 else "missed"
            lines.append(
                f"- 100k-pose grid, {config} ({r['poses']} poses, {r['edges']} edges): wall {r['wall']:.1f} s "
                f"({time_verdict} against 60 s), peak RSS {r['peak_rss_mb']:.0f} MB ({memory_verdict} "
                f"against 4096 MB), {r['iterations']} iterations, {r['termination']}.")
    if not any(r["poses"] >= 100000 for r in scale):
        lines.append("100k-pose grid: not run in this invocation (see --scale_poses).")
    return lines + [""]


def levers_section(results):
    rows = results.get("levers") or []
    if not rows:
        return []
    lines = ["## Where the time goes: levers", "",
             "Default objective (se3log), each lever alone on top of the default configuration unless "
             "named. Wall = median process time; split = Ceres' evaluation / linear solver / other "
             "(seconds, median). χ² verdict: ≤ means equal (within 1e-6 relative) or lower than the "
             "default's.", ""]
    for d in LEVER_DATASETS:
        dr = [r for r in rows if r["dataset"] == d]
        if not dr:
            continue
        default = dr[0]
        lines += [f"### {d}", "", "| variant | wall s | vs default | init s | solve s | eval / linear / other s "
                  "| iterations | g2o χ² | χ² vs default | termination | runs |",
                  "|---|---:|---:|---:|---:|---:|---:|---:|---|---|---:|"]
        for r in dr:
            if "error" in r:
                lines.append(f"| {r['variant']} | {r['error']} | | | | | | | | | |")
                continue
            ok = "error" not in default and same_or_lower(r["g2o_chi2_final"], default["g2o_chi2_final"])
            lines.append(
                f"| {r['variant']} | {r['wall']:.3f} | {r['wall'] / default['wall']:.2f} | {r['init_seconds']:.3f} | "
                f"{r['solve_seconds']:.3f} | {split_text(r)} | {r['iterations']} | {g(r['g2o_chi2_final'], 9)} | "
                f"{'≤' if ok else '**higher**'} | {r['termination']} | {r['runs']} |")
        lines.append("")
    return lines


def matrix_section(results):
    rows = results.get("matrix") or []
    if not rows:
        return []
    lines = ["## Matrix: parametrization × jacobians × init", "",
             "One table per objective and dataset. Ratio = this cell's wall / the Ceres-example cell's "
             "(quaternion, autodiff, init file, Ceres' initial radius 1e4) of the same objective and dataset, measured in this run "
             "(< 1 is faster). For generated graphs init *file* is the odometry composition. Split = "
             "Ceres' evaluation / linear solver / other, seconds. Runs = repetitions behind the median "
             "(fewer than asked when a cell exceeded the per-cell time budget).", ""]
    datasets = []
    for r in rows:
        if r["dataset"] not in datasets:
            datasets.append(r["dataset"])
    for objective in OBJECTIVES:
        lines += [f"### Objective {objective}", ""]
        for d in datasets:
            dr = [r for r in rows if r["dataset"] == d and r["objective"] == objective]
            base = find(dr, **BASELINE)
            first = next((r for r in dr if "error" not in r), None)
            size = f" ({first['poses']} poses, {first['edges']} edges)" if first else ""
            lines += [f"#### {d}, {objective}{size}", "",
                      "| parametrization | jacobians | init | wall s | ratio | iterations | final cost | g2o χ² "
                      "| termination | eval / linear / other s | runs |",
                      "|---|---|---|---:|---:|---:|---:|---:|---|---:|---:|"]
            for r in dr:
                if "error" in r:
                    lines.append(f"| {r['parametrization']} | {r['jacobians']} | {r['init']} | {r['error']} "
                                 "| | | | | | | |")
                    continue
                ratio = (f"{r['wall'] / base['wall']:.2f}" if base and "error" not in base else "–")
                mark = " (baseline)" if r is base else ""
                lines.append(
                    f"| {r['parametrization']} | {r['jacobians']} | {r['init']}{mark} | {r['wall']:.3f} | {ratio} | "
                    f"{r['iterations']} | {g(r['final_cost'], 9)} | {g(r['g2o_chi2_final'], 9)} | "
                    f"{r['termination']} | {split_text(r)} | {r['runs']} |")
            lines.append("")
    return lines


def basin_section(results):
    basin = results.get("basin")
    if not basin:
        return []
    lines = ["## Basin of convergence", "",
             f"Generated graph `{basin['graph']}`, rotation noise σ per axis of every measurement "
             f"(translation σ the generator's default), {basin['seeds']} seeds per level; start = the noisy "
             f"odometry composition (`--init=file`), and the chordal initialisation as a reference line. "
             f"Success: final cost within {SAME_COST_RELATIVE:g} relative of (or below) the cost of the same "
             f"solve started at the ground-truth poses (default configuration), with at most "
             f"{basin['max_iterations']} iterations.", "",
             "![basin](plots/basin.png)", "",
             "| σ rad | " + " | ".join(basin["lines"]) + " |",
             "|---:|" + "---:|" * len(basin["lines"])]
    for sigma in basin["levels"]:
        entries = [e for e in basin["runs"] if e["sigma"] == sigma]
        cells = []
        for line in basin["lines"]:
            ok = sum(basin_success(e, line) for e in entries)
            cells.append(f"{ok}/{len(entries)}")
        lines.append(f"| {sigma:.3f} | " + " | ".join(cells) + " |")
    return lines + [""]


def fit_exponent(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = statistics.mean(lx), statistics.mean(ly)
    sxx = sum((a - mx) ** 2 for a in lx)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sxx if sxx > 0 else float("nan")


def scale_fits(rows, config="default"):
    ok = [r for r in rows if r.get("config", "default") == config and "error" not in r and "skipped" not in r]
    if len(ok) < 2:
        return None
    edges = [r["edges"] for r in ok]
    return {"total": fit_exponent(edges, [r["wall"] for r in ok]),
            "per_iteration": fit_exponent(edges, [r["solve_seconds"] / max(1, r["iterations"]) for r in ok])}


def scale_section(results):
    rows = results.get("scale") or []
    if not rows:
        return []
    lines = ["## Scale: generated grids", "",
             "`liegraph_generate --shape=grid --poses=N --seed=1` (a 3-D lattice walked in snake order, loop "
             "closures to the lattice neighbours), solved with the default configuration (linear solver "
             "chosen from the predicted Cholesky work: sparse Cholesky up to 2e10 flops per step, else CGNR "
             "with function tolerance 1e-7), with the sparse Cholesky forced, and with "
             "`--linear_solver=cgnr` (conjugate gradients on the normal equations, block-Jacobi "
             "preconditioner) at the direct solver's function tolerance 1e-10. Grids above 10k poses are "
             "run once; a size whose predicted time exceeds the limit is skipped.", "",
             "![scale](plots/scale.png)", "",
             "| configuration | poses | edges | linear solver | wall s | init s | solve s | per iteration s "
             "| iterations | eval / linear / other s | peak RSS MB | g2o χ² | termination |",
             "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r in sorted(rows, key=lambda r: (r.get("config", "default"), r["poses"])):
        config = r.get("config", "default")
        if "skipped" in r or "error" in r:
            lines.append(f"| {config} | {r['poses']} | {r.get('edges', '')} | | {r.get('skipped') or r['error']} "
                         "| | | | | | | | |")
            continue
        lines.append(
            f"| {config} | {r['poses']} | {r['edges']} | {r.get('linear_solver', '?')} | {r['wall']:.2f} | {r['init_seconds']:.2f} | "
            f"{r['solve_seconds']:.2f} | {r['solve_seconds'] / max(1, r['iterations']):.3f} | {r['iterations']} | "
            f"{split_text(r)} | {r['peak_rss_mb']:.0f} | {g(r['g2o_chi2_final'], 9)} | {r['termination']} |")
    lines.append("")
    for config in sorted({r.get("config", "default") for r in rows}):
        fits = scale_fits(rows, config)
        if fits:
            lines.append(f"- {config}: fitted exponent (least squares, log-log) of total wall time against edges "
                         f"**{fits['total']:.2f}**, of time per iteration **{fits['per_iteration']:.2f}**.")
    return lines + [""]


def plots_section(results, plots_dir):
    lines = ["## Convergence", "",
             "Objective se3log, analytic Jacobians (and the Ceres-example cell): the relative suboptimality "
             "(f − f_best)/f_best against the iteration and against Ceres' cumulative time, f_best the lowest "
             "cost any configuration reached on that graph (log scale, so the rate of convergence is the "
             "slope). Colour: parametrization (black: the Ceres-example configuration); solid: init file, "
             "dashed: chordal (scripts/plot_style.py).", ""]
    for d in results.get("convergence_datasets", []):
        png = f"convergence-{d}.png"
        if os.path.exists(os.path.join(plots_dir, png)):
            lines += [f"![{d}](plots/{png})", ""]
    if results.get("trajectories"):
        lines += ["## Trajectories before and after (x–y projection)", ""]
        for d in results["trajectories"]:
            png = f"trajectory-{d}.png"
            if os.path.exists(os.path.join(plots_dir, png)):
                lines += [f"![{d}](plots/{png})", ""]
    return lines


def summary_section(results):
    lines = ["## What this shows", ""]
    matrix = results.get("matrix") or []
    for d in LEVER_DATASETS:
        default = find(matrix, dataset=d, objective="se3log", **DEFAULT)
        base = find(matrix, dataset=d, objective="se3log", **BASELINE)
        if default and base and "error" not in default and "error" not in base:
            lines.append(f"- {d}: default {default['wall']:.3f} s ({default['iterations']} iterations, g2o χ² "
                         f"{g(default['g2o_chi2_final'])}) vs the Ceres-example configuration {base['wall']:.3f} s "
                         f"({base['iterations']} iterations, χ² {g(base['g2o_chi2_final'])}): "
                         f"{default['wall'] / base['wall']:.2f}× its time.")
    for config, _ in SCALE_CONFIGS:
        fits = scale_fits(results.get("scale") or [], config)
        if fits:
            lines.append(f"- Scale ({config}): wall time grows as edges^{fits['total']:.2f} on generated grids.")
    notes = results.get("notes")
    if notes:
        lines += ["", notes.strip()]
    return lines + [""]


def write_report(results, path, plots_dir):
    info = results["machine"]
    quiet = results.get("polluted_runs", 0)
    lines = ["# liegraph benchmark report", "",
             "Reproduce (from the repository root):", "", "```", results["command"], "```", "",
             f"Machine: {info['nproc']} cores, {info['cpu']}, kernel {info['kernel']}, BLAS alternative "
             f"`{info['blas_alternative']}`; run started {info['date']}, took "
             f"{fmt_duration(results.get('elapsed', 0))}. "
             f"Runs started while a compiler was running: {quiet} of {results.get('total_runs', 0)} "
             f"({'quiet machine' if quiet == 0 else 'timings of those runs are polluted'}).", ""]
    blas = next((r["blas"] for section in ("levers", "matrix", "scale") for r in (results.get(section) or [])
                 if isinstance(r, dict) and r.get("blas") and not (r.get("env") or {}).get("LD_PRELOAD")), None)
    if blas:
        lines += [f"BLAS that CHOLMOD called in the default runs (the library defining `dgemm_`): `{blas}`.", ""]
    for rerun in results.get("reruns", []):
        lines += [f"Sections {', '.join(rerun['sections'])} re-run on {rerun['date']} with `{rerun['command']}` "
                  f"(tools rebuilt from the tree of that time; {rerun.get('polluted_runs', '?')} of "
                  f"{rerun.get('total_runs', '?')} runs "
                  f"started while a compiler was running, took {fmt_duration(rerun.get('elapsed', 0))}).", ""]
    lines += summary_section(results)
    lines += targets_section(results)
    lines += levers_section(results)
    lines += scale_section(results)
    lines += basin_section(results)
    lines += plots_section(results, plots_dir)
    lines += matrix_section(results)
    write_atomically(path, "\n".join(lines).rstrip() + "\n")


# --------------------------------------------------------------------------


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=5, help="repetitions per cell (median)")
    parser.add_argument("--cell_budget", type=float, default=30.0,
                        help="stop repeating a cell once its runs took this many seconds")
    parser.add_argument("--timeout", type=float, default=900.0, help="seconds before one run is abandoned")
    parser.add_argument("--build", default=os.path.join(root, "build-bench"))
    parser.add_argument("--datasets", default=os.path.join(root, "..", "shared", "datasets"))
    parser.add_argument("--work", default="/tmp/liegraph-bench", help="scratch directory (graphs, results.json)")
    parser.add_argument("--report", default=os.path.join(root, "bench", "report.md"))
    parser.add_argument("--plots", default=os.path.join(root, "bench", "plots"))
    parser.add_argument("--sections", default="levers,matrix,basin,scale,trajectories")
    parser.add_argument("--only_datasets", default="", help="comma-separated dataset names (default: all)")
    parser.add_argument("--generated", default="sphere,torus,grid", help="generated shapes in the matrix")
    parser.add_argument("--basin_graph", default="--shape=sphere --rings=10 --per_ring=20")
    parser.add_argument("--basin_levels", default="0.05,0.1,0.2,0.3,0.5,0.7,1,1.5,2,2.5,pi")
    parser.add_argument("--basin_seeds", type=int, default=20)
    parser.add_argument("--basin_max_iterations", type=int, default=200)
    parser.add_argument("--scale_poses", default="1000,10000,50000,100000")
    parser.add_argument("--scale_limit", type=float, default=300.0,
                        help="skip a scale run predicted to take longer than this (seconds)")
    parser.add_argument("--notes", default=os.path.join(root, "bench", "analysis.md"),
                        help="hand-written analysis included in the summary when present")
    parser.add_argument("--report_only", action="store_true", help="re-render from --work/results.json")
    parser.add_argument("--merge", action="store_true",
                        help="re-run only --sections and merge them into --work/results.json")
    parser.add_argument("--command", default="", help="the command line to print in the report")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    os.makedirs(args.plots, exist_ok=True)
    results_path = os.path.join(args.work, "results.json")

    if args.report_only:
        with open(results_path) as f:
            results = json.load(f)
    else:
        started = time.monotonic()
        tools = Tools(args.build, args.work, args.timeout)
        sections = set(args.sections.split(","))
        command = args.command or "scripts/benchmark.sh " + " ".join(shlex.quote(a) for a in sys.argv[1:])
        results = {"machine": machine_info(), "args": vars(args), "command": command,
                   "compilers_at_start": compilers_running()}
        if args.merge and os.path.exists(results_path):
            # Keep the earlier invocation's sections and its header; record
            # this one as a partial re-run.
            with open(results_path) as f:
                earlier = json.load(f)
            reruns = earlier.get("reruns", [])
            reruns.append({"command": command, "sections": sorted(sections), "date": results["machine"]["date"]})
            earlier["reruns"] = reruns
            results = earlier
        generated = [(s, []) for s in args.generated.split(",") if s]
        datasets = find_datasets(args.datasets, generated, tools)
        if args.only_datasets:
            keep = set(args.only_datasets.split(","))
            datasets = [d for d in datasets if d[0] in keep]
        log(f"benchmark: {len(datasets)} datasets: {', '.join(d[0] for d in datasets)}")
        if "levers" in sections:
            results["levers"] = [slim(r) for r in run_levers(tools, datasets, args)]
        if "matrix" in sections:
            matrix = run_matrix(tools, datasets, args)
            results["traces"] = {}
            for r in matrix:
                if "trace" in r and r["objective"] == "se3log" and (
                        r["jacobians"] == "analytic" or r["parametrization"] == "quaternion"):
                    key = f"{r['dataset']}|{r['parametrization']}|{r['jacobians']}|{r['init']}"
                    results["traces"][key] = r["trace"]
            results["matrix"] = [slim(r) for r in matrix]
            results["convergence_datasets"] = [d[0] for d in datasets]
        if "basin" in sections:
            results["basin"] = run_basin(tools, args)
        if "scale" in sections:
            results["scale"] = run_scale(tools, args)
        if "trajectories" in sections:
            results["trajectories"] = run_trajectories(tools, datasets)
        if args.merge and results.get("reruns"):
            rerun = results["reruns"][-1]
            rerun.update(elapsed=time.monotonic() - started, polluted_runs=tools.polluted_runs, total_runs=tools.runs)
        else:
            results["elapsed"] = time.monotonic() - started
            results["polluted_runs"] = tools.polluted_runs
            results["total_runs"] = tools.runs
        write_atomically(results_path, json.dumps(results))
    if os.path.exists(args.notes):
        with open(args.notes) as f:
            results["notes"] = f.read()
    plotter = os.path.join(root, "scripts", "plot_benchmark.py")
    subprocess.run(["/usr/bin/python3", plotter, results_path, args.plots], check=True)
    write_report(results, args.report, args.plots)
    log(f"benchmark: wrote {args.report} and plots in {args.plots}")


if __name__ == "__main__":
    main()
