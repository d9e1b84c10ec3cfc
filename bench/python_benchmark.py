#!/usr/bin/env python3
"""liegraph Python benchmark: what the Python module costs over the C++
library; writes bench/python.md.

1. solve() overhead: sphere2500 (../shared/datasets), default options.
   C++: bench/solve_call.cc times Solve() on a graph already read;
   Python: the same with liegraph.solve() (options parsed, GIL released,
   the report's fields and arrays built, report.graph made). Each process
   solves --calls times; its first call (cold heap) is left out; processes
   alternate C++/Python, --runs of each. Both use the C library's default
   heap, and again both with the malloc settings of the tool's --heap=keep.
2. so3.exp (3x3 matrices) and so3.exp_quaternion on 10^6 rotation vectors,
   with the default threads (one per core) and one thread, against scipy's
   Rotation.from_rotvec (quaternions, one thread), from_rotvec(...)
   .as_matrix() (the same output as so3.exp) and Rodrigues written in numpy.
   Medians of --repeat calls in one process, interleaved.

Run by scripts/benchmark-python.sh (which builds build-bench/ first).
"""
import argparse
import os
import platform
import statistics
import subprocess
import sys
import time

import numpy as np

SOLVE_SCRIPT = """
import sys, time, liegraph
graph = liegraph.read_g2o(sys.argv[1])
for _ in range(int(sys.argv[2])):
    start = time.perf_counter()
    report = liegraph.solve(graph, num_threads=int(sys.argv[3]))
    seconds = time.perf_counter() - start
    assert report.usable
    print(f"{seconds:.9f} {report.final_cost!r} {report.solve_call_seconds}",
          flush=True)
"""


def log(message):
    print(message, file=sys.stderr, flush=True)


def calls(command, env=None):
    out = subprocess.run(command, capture_output=True, text=True, env=env,
                         check=True).stdout.split("\n")
    rows = [line.split() for line in out if line.strip()]
    return [float(r[0]) for r in rows], [float(r[1]) for r in rows], \
        [float(r[2]) for r in rows if len(r) > 2]


# glibc's malloc settings of liegraph_solve's --heap=keep (TuneTheHeap), as
# environment variables: with them both processes keep freed memory, so the
# comparison does not hinge on each process's heap history.
KEPT_HEAP = {"MALLOC_MMAP_THRESHOLD_": str(32 << 20),
             "MALLOC_TRIM_THRESHOLD_": str(256 << 20),
             "MALLOC_TOP_PAD_": str(64 << 20)}


def solve_overhead(args, env, threads, heap):
    cpp, python, inner, costs = [], [], [], set()
    cpp_env = dict(os.environ, **heap)
    env = dict(env, **heap)
    for run in range(args.runs):
        log(f"solve overhead, num_threads={threads}, heap "
            f"{'kept' if heap else 'default'}: run {run + 1}/{args.runs}")
        seconds, cost, _ = calls([os.path.join(args.build, "bench",
                                               "liegraph_solve_call"),
                                  args.graph, str(args.calls), str(threads)],
                                 cpp_env)
        cpp += seconds[1:]
        costs.update(cost)
        seconds, cost, solve_call = calls(
            ["/usr/bin/python3", "-c", SOLVE_SCRIPT, args.graph,
             str(args.calls), str(threads)], env)
        python += seconds[1:]
        inner += [s - c for s, c in zip(seconds[1:], solve_call[1:])]
        costs.update(cost)
    return cpp, python, inner, costs


def rodrigues_numpy(w):
    theta = np.linalg.norm(w, axis=1)[:, None, None]
    K = np.zeros((len(w), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -w[:, 2], w[:, 1], -w[:, 0]
    K -= np.swapaxes(K, 1, 2)
    with np.errstate(invalid="ignore", divide="ignore"):
        a = np.where(theta > 1e-8, np.sin(theta) / theta, 1.0)
        b = np.where(theta > 1e-8, (1 - np.cos(theta)) / theta**2, 0.5)
    return np.eye(3) + a * K + b * (K @ K)


def so3_exp(args):
    import liegraph
    from scipy.spatial.transform import Rotation
    w = np.random.default_rng(1).normal(size=(args.vectors, 3))
    def threads(n, f):
        def run():
            liegraph.set_num_threads(n)
            try:
                return f()
            finally:
                liegraph.set_num_threads(0)
        return run
    cores = os.cpu_count()
    candidates = {
        f"liegraph.so3.exp (3x3 matrices), {cores} threads (default)":
            lambda: liegraph.so3.exp(w),
        "liegraph.so3.exp (3x3 matrices), 1 thread":
            threads(1, lambda: liegraph.so3.exp(w)),
        f"liegraph.so3.exp_quaternion, {cores} threads (default)":
            lambda: liegraph.so3.exp_quaternion(w),
        "liegraph.so3.exp_quaternion, 1 thread":
            threads(1, lambda: liegraph.so3.exp_quaternion(w)),
        "scipy Rotation.from_rotvec (quaternions)":
            lambda: Rotation.from_rotvec(w),
        "scipy Rotation.from_rotvec(w).as_matrix()":
            lambda: Rotation.from_rotvec(w).as_matrix(),
        "numpy Rodrigues (vectorised)": lambda: rodrigues_numpy(w),
    }
    np.testing.assert_allclose(liegraph.so3.exp(w),
                               Rotation.from_rotvec(w).as_matrix(), atol=1e-14)
    times = {name: [] for name in candidates}
    for k in range(args.repeat):  # interleaved, so drifts hit all alike
        for name, f in candidates.items():
            start = time.perf_counter()
            f()
            times[name].append(time.perf_counter() - start)
    return times


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", required=True)
    parser.add_argument("--graph", default=os.path.join(
        os.path.dirname(os.path.abspath(__file__)),
        "../../shared/datasets/sphere2500.g2o"))
    parser.add_argument("--runs", type=int, default=9)
    parser.add_argument("--calls", type=int, default=4)
    parser.add_argument("--vectors", type=int, default=10**6)
    parser.add_argument("--repeat", type=int, default=9)
    parser.add_argument("--report", default=os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "python.md"))
    parser.add_argument("--command", default="scripts/benchmark-python.sh")
    args = parser.parse_args()
    env = dict(os.environ, PYTHONPATH=os.path.join(args.build, "python"))
    sys.path.insert(0, env["PYTHONPATH"])
    lines = ["# Python module benchmark", "",
             f"Reproduce: `{args.command}` (writes this file). Machine: "
             f"{platform.machine()}, {os.cpu_count()} cores, "
             f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}.", ""]
    if os.path.exists(args.graph):
        lines += [
            f"## solve() on {os.path.basename(args.graph)}", "",
            f"Default options (and num_threads=1); {args.runs} processes of "
            f"each, alternating, {args.calls} solves per process, the first "
            "left out; with glibc's default heap, and with the heap kept "
            "(the malloc settings of the tool's --heap=keep, as MALLOC_* "
            "environment variables, in both processes), so that neither "
            "side's heap history decides. The ratios of whole solves move "
            "by a few percent either way with this machine's noise.", "",
            "| num_threads | heap | C++ `Solve()` (bench/solve_call.cc) | "
            "Python `liegraph.solve()` | Python / C++ | the binding's own "
            "time per call | final costs |",
            "|---|---|---:|---:|---:|---:|---|"]
        for threads, heap in ((0, {}), (1, {}), (0, KEPT_HEAP),
                              (1, KEPT_HEAP)):
            cpp, python, inner, costs = solve_overhead(args, env, threads,
                                                       heap)
            c, p = statistics.median(cpp), statistics.median(python)
            b = statistics.median(inner)
            lines.append(
                f"| {threads or 'default (all cores)'} | "
                f"{'kept (as --heap=keep)' if heap else 'glibc default'} | "
                f"{c:.4f} s "
                f"[{min(cpp):.3f}, {max(cpp):.3f}] | {p:.4f} s "
                f"[{min(python):.3f}, {max(python):.3f}] | **{p / c:.3f}** | "
                f"{1000 * b:.2f} ms ({100 * b / p:.2f} %) | "
                f"{'identical' if len(costs) == 1 else 'NOT identical'}: "
                f"{', '.join(repr(x) for x in sorted(costs))} |")
        lines += ["", f"Medians of {len(cpp)} calls [min, max]; target: "
                  "Python / C++ < 1.05. The binding's own time is, per "
                  "Python call, its wall time minus that of the C++ Solve() "
                  "call inside it (report.solve_call_seconds): options, "
                  "signal handling, the report's dict and arrays, "
                  "report.graph. It is free of the machine's noise, which "
                  "moves whole solves by more than that.", ""]
    else:
        log(f"{args.graph} is absent: the solve overhead is skipped")
        lines += [f"(solve overhead skipped: {args.graph} is absent)", ""]
    log("so3.exp")
    times = so3_exp(args)
    base = statistics.median(times["scipy Rotation.from_rotvec (quaternions)"])
    lines += [f"## so3.exp on {args.vectors:,} rotation vectors", "",
              f"Medians of {args.repeat} calls, interleaved, one process "
              "(scipy " + __import__("scipy").__version__ + ", numpy " +
              np.__version__ + ").", "",
              "| | median | vs scipy from_rotvec |", "|---|---:|---:|"]
    for name, t in times.items():
        m = statistics.median(t)
        lines.append(f"| {name} | {1000 * m:.1f} ms | {m / base:.2f} |")
    # Whole or not at all, as every report (bench/benchmark.py's write_atomically).
    with open(args.report + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(args.report + ".tmp", args.report)
    log(f"wrote {args.report}")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
