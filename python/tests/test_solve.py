"""solve() from Python: bit for bit the tool's solve, keywords and values as
the command line's, the summary's field names, metrics, callbacks, the GIL
released, Ctrl-C, and errors with the tool's messages."""
import ast
import inspect
import json
import os
import pathlib
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import liegraph
from conftest import dataset, run, tool


def solve_with_the_tool(path, tmp_path, *flags):
    out, summary = str(tmp_path / "out.g2o"), str(tmp_path / "summary.json")
    result = run([tool("liegraph_solve"), f"--input={path}", "--quiet",
                  f"--output={out}", f"--summary_json={summary}", *flags])
    assert result.returncode == 0, result.stderr
    return open(out).read(), json.load(open(summary))


CONFIGURATIONS = [
    ({}, []),
    ({"objective": "g2o", "parametrization": "quaternion",
      "jacobians": "autodiff"},
     ["--objective=g2o", "--parametrization=quaternion",
      "--jacobians=autodiff"]),
    ({"objective": "chordal", "certify": True},
     ["--objective=chordal", "--certify"]),
    ({"init": "odometry", "loss": "cauchy", "linear_solver": "cgnr",
      "function_tolerance": 1e-9},
     ["--init=odometry", "--loss=cauchy", "--linear_solver=cgnr",
      "--function_tolerance=1e-9"]),
    ({"robust": "gnc_tls"}, ["--robust=gnc_tls"]),
]


@pytest.mark.parametrize("keywords,flags", CONFIGURATIONS)
def test_a_solve_equals_the_tools_bit_for_bit(keywords, flags, tmp_path):
    graph, _ = liegraph.generate(shape="sphere", poses=400, seed=5,
                                 outlier_ratio=0.05)
    path = str(tmp_path / "in.g2o")
    liegraph.write_g2o(graph, path)
    graph = liegraph.read_g2o(path)
    written, summary = solve_with_the_tool(path, tmp_path, *flags)
    report = liegraph.solve(graph, **keywords)
    assert liegraph.format_g2o(report.graph) == written
    for field in ("final_cost", "initial_cost", "g2o_chi2_final",
                  "chordal_final", "iterations", "termination",
                  "linear_solver", "objective", "parametrization"):
        assert report.summary[field] == summary[field], field
    # The same fields, by the same names.
    assert list(report.summary) == list(summary)
    assert report.summary["poses"] == graph.num_vertices
    assert report.poses.shape == (graph.num_vertices, 7)


def test_a_planar_solve_equals_the_tools(tmp_path):
    graph, _ = liegraph.generate(shape="city", poses=500, seed=2)
    path = str(tmp_path / "in.g2o")
    liegraph.write_g2o(graph, path)
    written, summary = solve_with_the_tool(path, tmp_path)
    report = liegraph.solve(liegraph.read_g2o(path))
    assert liegraph.format_g2o(report.graph) == written
    assert report.final_cost == summary["final_cost"]
    assert report.poses.shape == (500, 3) and report.dimension == 2


def test_sphere2500_from_python_equals_the_tool(tmp_path):
    path = dataset("sphere2500.g2o")
    written, summary = solve_with_the_tool(path, tmp_path)
    report = liegraph.solve(liegraph.read_g2o(path))
    assert liegraph.format_g2o(report.graph) == written
    assert report.final_cost == summary["final_cost"]


def test_certify_climbs_the_staircase_from_a_saddle():
    # An 8-cycle of identity measurements whose poses wind once about z: a
    # saddle of the SE-Sync objective, whose optimum is 0.
    lines = []
    for k in range(8):
        half = np.pi * k / 8
        lines.append(f"VERTEX_SE3:QUAT {k} 0 0 0 0 0 {np.sin(half)!r} "
                     f"{np.cos(half)!r}")
    info = " ".join("1" if r == c else "0" for r in range(6) for c in range(r, 6))
    for k in range(8):
        lines.append(f"EDGE_SE3:QUAT {k} {(k + 1) % 8} 0 0 0 0 0 0 1 {info}")
    graph = liegraph.parse_g2o("\n".join(lines) + "\n")
    report = liegraph.solve(graph, objective="chordal", init="file", certify=True)
    assert report.certified and report.staircase_ran
    assert report.staircase_certified_rank >= 4
    assert report.chordal_final < 1e-12 < report.chordal_initial
    assert report.staircase_ranks.shape[1] == 8
    refused = liegraph.solve(graph, objective="chordal", init="file",
                             certify=True, staircase=False)
    assert not refused.certified and not refused.staircase_ran


def test_the_report_carries_the_summary_and_the_metrics_agree():
    graph, truth = liegraph.generate(shape="grid", poses=300, seed=1)
    report = liegraph.solve(graph, ground_truth=truth, certify=True)
    assert report.usable and report.termination == "CONVERGENCE"
    assert report.certified
    assert liegraph.g2o_chi2(graph, report.poses) == report.g2o_chi2_final
    assert liegraph.g2o_chi2(report.graph) == report.g2o_chi2_final
    assert (liegraph.chordal_objective(graph, report.poses) ==
            report.chordal_final)
    errors = liegraph.trajectory_errors(report.graph, truth)
    assert errors["ate_rmse_m"] == report.ate_rmse_m
    assert errors["matched"] == 300
    np.testing.assert_array_equal(report.initial_poses.shape, (300, 7))
    trace = report.trace
    assert trace.shape == (report.iterations + 1, 6)
    assert np.all(np.diff(trace[:, 0]) == 1)
    assert trace[-1, 1] == pytest.approx(report.final_cost, rel=1e-15)
    assert "final_cost" in dir(report)
    with pytest.raises(AttributeError, match="no field 'final_costs'"):
        report.final_costs


def test_a_ground_truth_path_works_like_the_tools_flag(tmp_path):
    graph, truth = liegraph.generate(shape="sphere", poses=200, seed=1)
    path = str(tmp_path / "truth.g2o")
    liegraph.write_g2o(truth, path)
    assert (liegraph.solve(graph, ground_truth=path).ate_rmse_m ==
            liegraph.solve(graph, ground_truth=truth).ate_rmse_m)


def test_robust_solves_list_their_outliers():
    graph, truth = liegraph.generate(shape="sphere", poses=400, seed=3,
                                     outlier_ratio=0.2)
    report = liegraph.solve(graph, robust="gnc_tls", ground_truth=truth)
    assert report.outliers == len(report.outlier_edge_indices) > 0
    clean = liegraph.solve(liegraph.generate(shape="sphere", poses=100)[0],
                           robust="gnc_tls")
    assert clean.outlier_edges.shape == (clean.outliers, 4)
    assert report.outlier_edges.shape == (report.outliers, 4)
    np.testing.assert_array_equal(
        report.outlier_edges[:, :2],
        graph.edges[report.outlier_edge_indices])
    assert report.edge_weights.shape == (graph.num_edges,)
    assert report.outlier_precision > 0.9 and report.outlier_recall > 0.9


def test_keywords_are_the_command_lines():
    defaults = liegraph.solve_option_defaults()
    result = run([tool("liegraph_solve"), "--help"])
    for name in defaults:
        if not name.startswith("on_") and name != "trusted_edge_indices":
            assert f"-{name} " in result.stdout or f"-{name}(" in \
                result.stdout, name
    signature = inspect.signature(liegraph.solve)
    assert list(signature.parameters)[2:] == list(defaults)
    assert signature.parameters["objective"].default == "se3log"
    assert "parametrization" in liegraph.solve.__doc__


def test_the_type_stubs_match_the_module():
    stub = pathlib.Path(liegraph.__file__).with_name("__init__.pyi")
    tree = ast.parse(stub.read_text())
    solve = next(node for node in tree.body
                 if isinstance(node, ast.FunctionDef) and node.name == "solve")
    names = [a.arg for a in solve.args.kwonlyargs]
    defaults = [ast.literal_eval(d) for d in solve.args.kw_defaults]
    expected = {"ground_truth": None, **liegraph.solve_option_defaults()}
    assert names == list(expected)
    assert defaults == list(expected.values())
    stubbed = {node.name for node in tree.body
               if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    public = {n for n in liegraph.__all__
              if n not in ("so3", "se3", "so2", "se2")}
    assert public <= stubbed
    for group in ("so3", "se3", "so2", "se2"):
        tree = ast.parse(stub.with_name(f"{group}.pyi").read_text())
        functions = {n.name for n in tree.body
                     if isinstance(n, ast.FunctionDef)}
        module = getattr(liegraph, group)
        assert functions == {n for n in dir(module) if not n.startswith("_")}


def test_bad_keywords_raise_naming_them():
    graph, _ = liegraph.generate(shape="sphere", poses=100)
    with pytest.raises(TypeError,
                       match="unexpected keyword argument 'objectiv'"):
        liegraph.solve(graph, objectiv="g2o")
    with pytest.raises(liegraph.InvalidArgumentError,
                       match=r"unknown value 'se4' for parametrization "
                       r"\(expected "):
        liegraph.solve(graph, parametrization="se4")
    with pytest.raises(ValueError, match=r"loss_scale must be > 0 \(got -1"):
        liegraph.solve(graph, loss="huber", loss_scale=-1)
    with pytest.raises(TypeError, match="max_iterations must be an int"):
        liegraph.solve(graph, max_iterations=1.5)
    with pytest.raises(TypeError, match="certify must be a bool"):
        liegraph.solve(graph, certify=1)
    with pytest.raises(TypeError, match="objective must be a str"):
        liegraph.solve(graph, objective=3)
    with pytest.raises(TypeError, match="on_iteration must be callable"):
        liegraph.solve(graph, on_iteration=5)
    with pytest.raises(liegraph.InvalidArgumentError,
                       match="unknown value 'lu' for linear_solver "
                       r"\(expected auto, "):
        liegraph.solve(graph, linear_solver="lu")


def test_graph_errors_carry_the_tools_message_and_suggestion(tmp_path):
    # Two components: the tool suggests --fix_each_component.
    text = ("VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
            "VERTEX_SE3:QUAT 2 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 3 1 0 0 0 0 0 1\n"
            "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 "
            "0 0 1 0 1\n"
            "EDGE_SE3:QUAT 2 3 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 "
            "0 0 1 0 1\n")
    path = tmp_path / "two.g2o"
    path.write_text(text)
    result = run([tool("liegraph_solve"), f"--input={path}", "--quiet"])
    assert result.returncode == 2
    tool_line = result.stderr.strip().splitlines()[-1]
    with pytest.raises(liegraph.InvalidInputError) as error:
        liegraph.solve(liegraph.read_g2o(str(path)))
    message = str(error.value)
    assert message.endswith("; pass fix_each_component=True")
    assert tool_line == ("liegraph_solve: " +
                         message.replace("fix_each_component=True",
                                         "--fix_each_component"))
    assert liegraph.solve(liegraph.read_g2o(str(path)),
                          fix_each_component=True).components == 2


def test_callbacks_see_the_solve_and_their_errors_stop_it():
    graph, _ = liegraph.generate(shape="sphere", poses=400, seed=1)
    iterations, phases = [], []
    report = liegraph.solve(graph, init="odometry",
                            on_iteration=iterations.append,
                            on_phase=phases.append)
    assert [it["iteration"] for it in iterations] == list(
        range(report.iterations + 1))
    assert iterations[-1]["cost"] == report.final_cost
    assert [p["phase"] for p in phases if p["finished"]] == [
        "check", "init", "build", "solve"]

    def fail(_):
        raise RuntimeError("stop here")
    with pytest.raises(RuntimeError, match="stop here"):
        liegraph.solve(graph, init="odometry", on_iteration=fail)


def test_the_gil_is_released_while_solving():
    graph, _ = liegraph.generate(shape="grid", poses=8000, seed=1)
    gaps = [0.0]
    done = threading.Event()

    def count():  # the longest stretch this thread could not run
        last = time.perf_counter()
        while not done.is_set():
            now = time.perf_counter()
            gaps[0] = max(gaps[0], now - last)
            last = now
    thread = threading.Thread(target=count)
    thread.start()
    try:
        time.sleep(0.05)
        start = time.perf_counter()
        liegraph.solve(graph, init="odometry", num_threads=1)
        seconds = time.perf_counter() - start
    finally:
        done.set()
        thread.join()
    # Holding the GIL, the other thread could not have run for `seconds`.
    assert seconds > 0.2
    assert gaps[0] < seconds / 3


def test_ctrl_c_interrupts_the_solve_cleanly():
    graph, _ = liegraph.generate(shape="grid", poses=2000, seed=1)

    def interrupt(iteration):
        if iteration["iteration"] == 1:
            os.kill(os.getpid(), signal.SIGINT)
    with pytest.raises(KeyboardInterrupt) as error:
        liegraph.solve(graph, init="odometry", on_iteration=interrupt,
                       function_tolerance=1e-16, gradient_tolerance=0,
                       parameter_tolerance=0)
    report = error.value.report
    assert report.termination == "INTERRUPTED" and report.interrupted
    assert report.iterations <= 3
    assert np.all(np.isfinite(report.poses))
    # Python's own handling is back: Ctrl-C now raises KeyboardInterrupt at
    # once, outside any solve.
    with pytest.raises(KeyboardInterrupt) as plain:
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(1)
    assert not hasattr(plain.value, "report")


def test_ctrl_c_reaches_the_solve_a_callback_started():
    graph, _ = liegraph.generate(shape="grid", poses=500, seed=1)
    inner = []

    def nested(phase):
        if phase["phase"] == "solve" and not phase["finished"] and not inner:
            inner.append(liegraph.solve(graph, init="odometry"))
            os.kill(os.getpid(), signal.SIGINT)  # after the nested solve
    with pytest.raises(KeyboardInterrupt) as error:
        liegraph.solve(graph, init="odometry", on_phase=nested,
                       function_tolerance=1e-16, gradient_tolerance=0,
                       parameter_tolerance=0, max_iterations=1000)
    assert inner[0].termination == "CONVERGENCE"
    assert error.value.report.termination == "INTERRUPTED"


def test_a_program_that_ignores_sigint_keeps_ignoring_it():
    graph, _ = liegraph.generate(shape="grid", poses=500, seed=1)

    def interrupt(iteration):
        if iteration["iteration"] == 1:
            os.kill(os.getpid(), signal.SIGINT)
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        report = liegraph.solve(graph, init="odometry", on_iteration=interrupt)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert report.termination == "CONVERGENCE"


def test_ctrl_c_in_a_script_stops_it_as_python_does(tmp_path):
    # A real SIGINT from outside, while the solve runs.
    script = tmp_path / "solve.py"
    script.write_text(
        "import liegraph\n"
        "graph, _ = liegraph.generate(shape='grid', poses=20000, seed=1)\n"
        "def started(phase):\n"
        "    if phase['phase'] == 'solve' and not phase['finished']:\n"
        "        print('solving', flush=True)\n"
        "liegraph.solve(graph, linear_solver='cgnr', max_iterations=1000,\n"
        "               function_tolerance=1e-16, gradient_tolerance=0,\n"
        "               parameter_tolerance=0, on_phase=started)\n"
        "print('finished')\n")
    process = subprocess.Popen(["/usr/bin/python3", str(script)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, env=os.environ)
    assert process.stdout.readline() == "solving\n"
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=120)
    assert "finished" not in out
    assert "KeyboardInterrupt: interrupted: error.report" in err
    # As for any KeyboardInterrupt: the interpreter dies by SIGINT.
    assert process.returncode in (-signal.SIGINT, 128 + signal.SIGINT)


def test_keyword_values_take_numpy_scalars_and_paths(tmp_path):
    graph, truth = liegraph.generate(shape="sphere", poses=100, seed=1)
    report = liegraph.solve(graph, max_iterations=np.int64(5),
                            loss_scale=np.float32(2), certify=np.bool_(False),
                            trusted_edge_indices=np.arange(3))
    assert report.usable
    path = tmp_path / "truth.g2o"
    liegraph.write_g2o(truth, path)  # a pathlib.Path
    assert liegraph.read_g2o(path).num_vertices == 100
    assert liegraph.solve(graph, ground_truth=path).ate_rmse_m >= 0
    with pytest.raises(liegraph.InvalidArgumentError,
                       match=r"max_iterations must be in \[-2147483648, "
                       r"2147483647\] \(got 1099511627776\)"):
        liegraph.solve(graph, max_iterations=2**40)
    with pytest.raises(TypeError, match="ground_truth must be a path"):
        liegraph.solve(graph, ground_truth=3)
    planar, _ = liegraph.generate(shape="manhattan", poses=100)
    with pytest.raises(TypeError, match="ground_truth must be a PoseGraph "
                       "like the graph"):
        liegraph.solve(graph, ground_truth=planar)
    planar_path = tmp_path / "planar.g2o"
    liegraph.write_g2o(planar, planar_path)
    with pytest.raises(liegraph.InvalidInputError,
                       match="a planar graph, but the input is 3-D"):
        liegraph.solve(graph, ground_truth=planar_path)
