"""The peer solvers the benchmarks run beside liegraph: where they are, how
to run each on a g2o file, and what each reached, read back in liegraph's
terms (g2o χ², SE-Sync objective) from the poses it wrote or the numbers it
printed.

None of them is a Debian package. ../shared/peers/build-peers.sh (outside
this repository, by the workplace's rule that no recipe building another
project's code is committed) builds them from the public snapshots:
SE-Sync 9b631b6 with its pinned submodules, g2o 20241228_git, GTSAM 4.3a0
(0ffe6c9) with two small g2o drivers, and Ceres 2.1.0's pose_graph_2d/3d
examples against Debian's Ceres. Point the benchmarks at them with

  LIEGRAPH_PEERS=DIR      the folder build-peers.sh filled (its $PEERS)

or one variable per peer (each overrides LIEGRAPH_PEERS for its peer):

  LIEGRAPH_PEER_SESYNC   SE-Sync-precise    LIEGRAPH_PEER_G2O     g2o
  LIEGRAPH_PEER_GTSAM3   gtsam_pose3_g2o    LIEGRAPH_PEER_GTSAM2  gtsam_pose2_g2o
  LIEGRAPH_PEER_CERES3   pose_graph_3d      LIEGRAPH_PEER_CERES2  pose_graph_2d

A peer that is not there is skipped, and the report says so.
"""
import os
import re
import shutil
import subprocess
import tempfile
import time

PEERS = {
    "sesync": ("LIEGRAPH_PEER_SESYNC", "sesync/bin/SE-Sync-precise"),
    "g2o": ("LIEGRAPH_PEER_G2O", "bin/g2o"),
    "gtsam3": ("LIEGRAPH_PEER_GTSAM3", "bin/gtsam_pose3_g2o"),
    "gtsam2": ("LIEGRAPH_PEER_GTSAM2", "bin/gtsam_pose2_g2o"),
    "ceres3": ("LIEGRAPH_PEER_CERES3", "bin/pose_graph_3d"),
    "ceres2": ("LIEGRAPH_PEER_CERES2", "bin/pose_graph_2d"),
}


def find_peers(environ=os.environ):
    """{peer: executable} for the peers that are there."""
    found = {}
    prefix = environ.get("LIEGRAPH_PEERS", "")
    for name, (variable, relative) in PEERS.items():
        path = environ.get(variable) or (os.path.join(prefix, relative) if prefix else "")
        if path and os.access(path, os.X_OK):
            found[name] = path
    return found


def missing_peers(found):
    return [name for name in PEERS if name not in found]


def _run(command, cwd=None, timeout=600, env=None):
    """Runs a peer; (wall seconds, stdout + stderr, exit code)."""
    run_env = dict(os.environ)
    # Debian's CHOLMOD forks 4 OpenMP threads per supernode unless this is
    # set at process start; every program here runs on one thread.
    run_env.setdefault("OMP_THREAD_LIMIT", "1")
    if env:
        run_env.update(env)
    start = time.perf_counter()
    try:
        done = subprocess.run(command, cwd=cwd, env=run_env, capture_output=True, text=True,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        return float(timeout), "timeout", -1
    return time.perf_counter() - start, done.stdout + done.stderr, done.returncode


def _number(pattern, text, group=1):
    match = re.search(pattern, text, re.MULTILINE)
    return float(match.group(group)) if match else None


def _with_poses(graph_path, poses, out_path, planar):
    """The g2o file at graph_path with its vertex lines replaced by `poses`
    ({id: [numbers]}): a peer's answer, for liegraph_solve to evaluate."""
    tag = "VERTEX_SE2" if planar else "VERTEX_SE3:QUAT"
    with open(graph_path) as f, open(out_path + ".tmp", "w") as out:
        for vid in sorted(poses):
            out.write(tag + " " + str(vid) + " " + " ".join(repr(x) for x in poses[vid]) + "\n")
        for line in f:
            if line.startswith("EDGE"):
                out.write(line)
    os.replace(out_path + ".tmp", out_path)  # whole or not at all


def _failure(text, code, wall):
    """A peer that failed: its last line of output (or its exit code)."""
    return {"error": (text.strip().splitlines() or ["exit %d" % code])[-1][:200], "wall": wall}


def run_sesync(binary, graph, tight=False, timeout=600):
    """SE-Sync's objective of its rounded poses, its certificate and time."""
    command = [binary, graph, "--quiet"] + (["--tight"] if tight else [])
    wall, text, code = _run(command, timeout=timeout)
    if code != 0:
        return _failure(text, code, wall)
    return {
        "wall": wall,
        "sesync_f": _number(r"^F\(xhat\) rounded\s*=\s*(\S+)", text),
        "sesync_sdp": _number(r"^F\(Y\) SDP value\s*=\s*(\S+)", text),
        "certified": "GlobalOpt" in text,
        "iterations": _number(r"TNT iterations (\d+)", text),
    }


def run_g2o(binary, graph, work, planar, evaluate, timeout=600):
    """g2o's Levenberg–Marquardt (CHOLMOD, 100 iterations) from the file's
    poses; its output file evaluated by liegraph."""
    out = os.path.join(work, "peer_g2o_out.g2o")
    if os.path.exists(out):
        os.remove(out)
    wall, text, code = _run([binary, "-v", "-solver", "lm_var_cholmod", "-i", "100", "-o", out, graph],
                            timeout=timeout)
    if code != 0 or not os.path.exists(out):
        return _failure(text, code, wall)
    iterations = re.findall(r"^iteration= (\d+)", text, re.MULTILINE)
    printed = re.findall(r"chi2= (\S+)", text)
    result = evaluate(out)
    result.update({"wall": wall, "iterations": int(iterations[-1]) + 1 if iterations else None,
                   "g2o_printed_chi2": float(printed[-1]) if printed else None})
    return result


def run_gtsam(binary, graph, method, chordal, planar, timeout=600):
    """GTSAM's Gauss–Newton or LM through the drivers; 3-D with the
    information rescaled to g2o's convention (g2oinfo) so that it minimises
    g2o's χ². Its printed g2o χ² of the result."""
    command = [binary, graph, method]
    if not planar:
        command += (["chordal"] if chordal else []) + ["g2oinfo"]
    wall, text, code = _run(command, timeout=timeout)
    if code != 0:
        return _failure(text, code, wall)
    return {
        "wall": wall,
        "g2o_chi2_final": _number(r"^chi2_g2o final\s*\(g2o EdgeSE\d error\)\s*=\s*(\S+)", text),
        "iterations": _number(r"^iterations = (\d+)", text),
    }


def _read_ceres_poses(path, planar):
    poses = {}
    with open(path) as f:
        for line in f:
            fields = line.split()
            if not fields:
                continue
            values = [float(x) for x in fields[1:]]
            poses[int(fields[0])] = values  # x y yaw, or x y z qx qy qz qw
    return poses


def run_ceres_example(binary, graph, work, planar, evaluate, timeout=600):
    """Ceres' pose_graph_2d/3d example from the file's poses; the poses it
    printed (6 significant digits) evaluated by liegraph."""
    folder = tempfile.mkdtemp(dir=work, prefix="ceres_example_")
    try:
        wall, text, code = _run([binary, f"--input={os.path.abspath(graph)}"], cwd=folder, timeout=timeout)
        optimized = os.path.join(folder, "poses_optimized.txt")
        if code != 0 or not os.path.exists(optimized):
            return _failure(text, code, wall)
        answer = os.path.join(work, "peer_ceres_out.g2o")
        _with_poses(graph, _read_ceres_poses(optimized, planar), answer, planar)
        result = evaluate(answer)
        result.update({"wall": wall, "iterations": _number(r"Iterations\s*:?\s*(\d+)", text)})
        return result
    finally:
        shutil.rmtree(folder, ignore_errors=True)
