"""Graphs from Python: arrays, files (exact round trips), generation equal to
liegraph_generate's, and bad input raising the tools' messages."""
import glob
import os

import numpy as np
import pytest

import liegraph
from conftest import DATASETS_DIR, dataset, run, tool


def assert_same_graph(a, b):
    assert type(a) is type(b)
    for field in ("ids", "poses", "edges", "measurements", "information",
                  "fixed"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field),
                                      err_msg=field)


def test_arrays_describe_the_graph():
    graph, truth = liegraph.generate(shape="grid", poses=64, seed=3)
    assert graph.dimension == 3
    n, m = graph.num_vertices, graph.num_edges
    assert graph.poses.shape == (n, 7) and graph.ids.shape == (n,)
    assert graph.edges.shape == (m, 2) and graph.measurements.shape == (m, 7)
    assert graph.information.shape == (m, 6, 6)
    np.testing.assert_array_equal(graph.information,
                                  np.swapaxes(graph.information, 1, 2))
    # edge_indices are rows of poses, edges are ids.
    np.testing.assert_array_equal(graph.ids[graph.edge_indices], graph.edges)
    # Unit quaternions with w >= 0.
    np.testing.assert_allclose(np.linalg.norm(graph.poses[:, 3:], axis=1), 1,
                               atol=1e-15)
    assert np.all(graph.poses[:, 6] >= 0)
    assert truth.num_vertices == n


def test_a_graph_built_from_arrays_equals_the_original():
    graph, _ = liegraph.generate(shape="sphere", poses=100, seed=2)
    rebuilt = liegraph.PoseGraph(graph.poses, graph.edges, graph.measurements,
                                 graph.information, ids=graph.ids,
                                 fixed=graph.fixed)
    assert_same_graph(rebuilt, graph)
    assert liegraph.format_g2o(rebuilt) == liegraph.format_g2o(graph)
    planar, _ = liegraph.generate(shape="manhattan", poses=200, seed=2)
    assert isinstance(planar, liegraph.PoseGraph2D)
    assert planar.poses.shape[1] == 3 and planar.information.shape[1:] == (3, 3)
    assert_same_graph(liegraph.PoseGraph2D(planar.poses, planar.edges,
                                           planar.measurements,
                                           planar.information,
                                           ids=planar.ids,
                                           fixed=planar.fixed), planar)
    # Defaults: ids 0..N-1, identity information.
    g = liegraph.PoseGraph([[0, 0, 0, 0, 0, 0, 1]] * 2, [[0, 1]],
                           [[1, 0, 0, 0, 0, 0, 1]])
    np.testing.assert_array_equal(g.ids, [0, 1])
    np.testing.assert_array_equal(g.information[0], np.eye(6))


def test_with_poses_keeps_the_edges():
    graph, truth = liegraph.generate(shape="torus", poses=200, seed=4)
    moved = graph.with_poses(truth.poses)
    np.testing.assert_array_equal(moved.poses, truth.poses)
    np.testing.assert_array_equal(moved.measurements, graph.measurements)
    with pytest.raises(ValueError, match=r"with_poses: poses must have 200 "
                       r"rows of shape \(7,\) \(got shape \(3, 7\)\)"):
        graph.with_poses(np.zeros((3, 7)))


def round_trip(graph, tmp_path):
    path = str(tmp_path / "graph.g2o")
    liegraph.write_g2o(graph, path)
    again = liegraph.read_g2o(path)
    assert_same_graph(again, graph)
    assert liegraph.format_g2o(again) == open(path).read()
    return again


def test_read_write_read_is_exact_on_generated_graphs(tmp_path):
    for shape in ("sphere", "grid", "random", "city"):
        graph, _ = liegraph.generate(shape=shape, poses=300, seed=9)
        round_trip(round_trip(graph, tmp_path), tmp_path)


def test_read_write_read_is_exact_on_the_public_graphs(tmp_path):
    files = sorted(glob.glob(str(DATASETS_DIR / "*.g2o")))
    if not files:
        pytest.skip(f"no public graphs in {DATASETS_DIR}")
    for path in files:
        first = liegraph.read_g2o(path)
        written = str(tmp_path / "first.g2o")
        liegraph.write_g2o(first, written)
        assert_same_graph(round_trip(liegraph.read_g2o(written), tmp_path),
                          liegraph.read_g2o(written))


def test_the_public_graphs_read_as_the_tool_reads_them(tmp_path):
    path = dataset("sphere2500.g2o")
    graph = liegraph.read_g2o(path)
    assert (graph.num_vertices, graph.num_edges) == (2500, 4949)
    out = str(tmp_path / "tool.g2o")
    result = run([tool("liegraph_solve"), f"--input={path}",
                  "--max_iterations=0", "--init=file", "--quiet",
                  f"--output={out}"])
    assert result.returncode == 0, result.stderr
    assert open(out).read() == liegraph.format_g2o(graph)
    planar = liegraph.read_g2o(dataset("CSAIL.g2o"))
    assert isinstance(planar, liegraph.PoseGraph2D)
    assert planar.implied_vertices == planar.num_vertices  # edge-only file
    with pytest.raises(liegraph.InvalidInputError,
                       match="a planar graph, but dimension=3 asks for 3-D"):
        liegraph.read_g2o(dataset("CSAIL.g2o"), dimension=3)


def test_generate_equals_liegraph_generate(tmp_path):
    for shape, extra in (("sphere", []), ("grid", ["--outlier_ratio=0.1"]),
                         ("manhattan", [])):
        out, truth = str(tmp_path / "g.g2o"), str(tmp_path / "t.g2o")
        result = run([tool("liegraph_generate"), f"--shape={shape}",
                      "--poses=400", "--seed=7", f"--output={out}",
                      f"--ground_truth={truth}"] + extra)
        assert result.returncode == 0, result.stderr
        ratio = 0.1 if extra else 0.0
        graph, true_graph, labels = liegraph.generate(
            shape=shape, poses=400, seed=7, outlier_ratio=ratio, labels=True)
        assert liegraph.format_g2o(graph) == open(out).read()
        assert liegraph.format_g2o(true_graph) == open(truth).read()
        assert labels["outlier"].dtype == bool
        assert labels["outlier"].sum() == graph.num_edges - true_graph.num_edges


def test_add_outliers_is_the_generators_protocol():
    graph, _ = liegraph.generate(shape="sphere", poses=400, seed=1)
    corrupted, is_outlier = liegraph.add_outliers(graph, 25, seed=3)
    assert corrupted.num_edges == graph.num_edges + 25
    assert is_outlier.sum() == 25 and is_outlier[-25:].all()
    again, _ = liegraph.add_outliers(graph, 25, seed=3)
    assert_same_graph(again, corrupted)


def test_add_outliers_policies_match_the_tool(tmp_path):
    graph, truth = liegraph.generate(shape="grid", poses=200, seed=2)
    clean, ref = str(tmp_path / "clean.g2o"), str(tmp_path / "ref.g2o")
    liegraph.write_g2o(graph, clean)
    liegraph.write_g2o(truth, ref)
    for policy in ("random", "local", "random_grouped", "local_grouped"):
        out = str(tmp_path / f"{policy}.g2o")
        result = run([tool("liegraph_generate"), f"--input={clean}",
                      f"--reference={ref}", "--add_outliers=12", "--seed=4",
                      f"--outlier_policy={policy}", "--outlier_group_size=4",
                      "--outlier_offset_translation=2",
                      "--outlier_offset_rotation=0.3", f"--output={out}"])
        assert result.returncode == 0, result.stderr
        corrupted, is_outlier = liegraph.add_outliers(
            graph, 12, seed=4, policy=policy, group_size=4,
            offset_translation=2.0, offset_rotation=0.3,
            reference=truth.poses)
        assert is_outlier.sum() == 12 and is_outlier[-12:].all()
        assert liegraph.format_g2o(corrupted) == open(out).read()
        added = corrupted.edges[-12:]
        assert (np.abs(added[:, 1] - added[:, 0]) >= 2).all()
        if policy.endswith("grouped"):
            first = added[0::4]
            for m in range(1, 4):
                np.testing.assert_array_equal(added[m::4], first + m)
    with pytest.raises(liegraph.InvalidArgumentError,
                       match="policy must be one of random, local, "
                             "random_grouped, local_grouped"):
        liegraph.add_outliers(graph, 3, policy="clustered")


def test_scale_information_multiplies_every_information():
    graph, _ = liegraph.generate(shape="sphere", poses=100, seed=1)
    scaled = liegraph.scale_information(graph, 100.0)
    np.testing.assert_array_equal(scaled.information, 100.0 * graph.information)
    np.testing.assert_array_equal(scaled.measurements, graph.measurements)
    with pytest.raises(liegraph.InvalidArgumentError, match="> 0"):
        liegraph.scale_information(graph, 0.0)


def test_tum_output(tmp_path):
    graph, _ = liegraph.generate(shape="sphere", poses=100, seed=1)
    path = str(tmp_path / "t.tum")
    liegraph.write_tum(graph, path)
    rows = np.loadtxt(path)
    np.testing.assert_array_equal(rows[:, 0], graph.ids)
    np.testing.assert_allclose(rows[:, 1:], graph.poses, rtol=1e-15)


BAD_FILES = {
    "few_values.g2o": "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
                      "VERTEX_SE3:QUAT 1 0 0 0 0 0 0\n",
    "unknown_vertex.g2o": "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
                          "EDGE_SE3:QUAT 0 5 1 0 0 0 0 0 1 " +
                          " ".join(["1 0 0 0 0 0", "1 0 0 0 0", "1 0 0 0",
                                    "1 0 0", "1 0", "1"]) + "\n",
    "not_a_number.g2o": "VERTEX_SE3:QUAT 0 0 0 x 0 0 0 1\n",
    "mixed.g2o": "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE2 1 0 0 0\n",
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_bad_files_raise_the_tools_message(name, tmp_path):
    path = tmp_path / name
    path.write_text(BAD_FILES[name])
    result = run([tool("liegraph_solve"), f"--input={path}", "--quiet"])
    assert result.returncode == 2
    line = result.stderr.strip().splitlines()[-1]
    prefix = "liegraph_solve: "
    assert line.startswith(prefix)
    with pytest.raises(liegraph.InvalidInputError) as error:
        liegraph.read_g2o(str(path))
    assert str(error.value) == line[len(prefix):]
    assert f"{path}:" in str(error.value)  # file:line: reason
    with pytest.raises(liegraph.InvalidInputError) as parsed:
        liegraph.parse_g2o(BAD_FILES[name], name=str(path))
    assert str(parsed.value) == str(error.value)


def test_a_missing_file_is_an_error_not_a_crash(tmp_path):
    with pytest.raises(liegraph.InvalidInputError, match="cannot open"):
        liegraph.read_g2o(str(tmp_path / "missing.g2o"))
    with pytest.raises(liegraph.IoError):
        graph, _ = liegraph.generate(poses=100)
        liegraph.write_g2o(graph, str(tmp_path / "no" / "such" / "dir.g2o"))
    assert not os.listdir(tmp_path)  # nothing half-written


def test_errors_are_the_builtin_exceptions_the_readme_names(tmp_path):
    # What a caller that does not know liegraph's classes catches.
    path = tmp_path / "bad.g2o"
    path.write_text("VERTEX_SE3:QUAT 0 0 0 0 0 0 0\n")
    with pytest.raises(ValueError, match=f"{path}:1:"):
        liegraph.read_g2o(str(path))
    graph, _ = liegraph.generate(poses=20)
    with pytest.raises(OSError):
        liegraph.write_g2o(graph, str(tmp_path / "no" / "dir.g2o"))
    assert issubclass(liegraph.InvalidInputError, ValueError)
    assert issubclass(liegraph.IoError, OSError)
    assert not issubclass(liegraph.IoError, ValueError)


def test_bad_arrays_raise_naming_the_argument():
    pose = [[0, 0, 0, 0, 0, 0, 1]] * 2
    with pytest.raises(ValueError, match=r"PoseGraph: edges must have shape "
                       r"\(N, 2\)"):
        liegraph.PoseGraph(pose, [[0, 1, 2]], [pose[0]])
    with pytest.raises(ValueError, match="measurements must have 1 rows"):
        liegraph.PoseGraph(pose, [[0, 1]], pose)
    with pytest.raises(TypeError, match="edges must be an array of integer "
                       "ids"):
        liegraph.PoseGraph(pose, [[0.5, 1.0]], [pose[0]])
    with pytest.raises(TypeError, match="poses must be an array of numbers"):
        liegraph.PoseGraph([["a"] * 7], [], [])
    with pytest.raises(liegraph.InvalidInputError,
                       match="edge 0 -> 9.*vertex"):
        liegraph.PoseGraph(pose, [[0, 9]], [pose[0]])
    with pytest.raises(liegraph.InvalidInputError, match="not finite"):
        liegraph.PoseGraph([[np.nan, 0, 0, 0, 0, 0, 1]], [], [])
    with pytest.raises(liegraph.InvalidInputError,
                       match=r"PoseGraph: poses\[1\]: quaternion norm 0"):
        liegraph.PoseGraph([pose[0], [0] * 7], [[0, 1]], [pose[0]])
    with pytest.raises(liegraph.InvalidInputError,
                       match=r"measurements\[0\]: quaternion norm 0"):
        liegraph.PoseGraph(pose, [[0, 1]], [[0] * 7])
    with pytest.warns(UserWarning, match="norm other than 1; normalised"):
        g = liegraph.PoseGraph([[0, 0, 0, 0, 0, 0, 2]] * 2, [[0, 1]],
                               [pose[0]])
    np.testing.assert_array_equal(g.poses[0], pose[0])
    with pytest.raises(ValueError, match="ids holds an id above 2\\^63"):
        liegraph.PoseGraph(pose, [[0, 1]], [pose[0]],
                           ids=np.array([0, 2**63], dtype=np.uint64))
    with pytest.raises(ValueError, match=r"poses must have shape"):
        liegraph.PoseGraph(np.zeros((5, 0)), [], [])
    with pytest.raises(TypeError, match="dimension must be an int"):
        liegraph.parse_g2o("", dimension="3")
    with pytest.raises(TypeError, match="path must be a path"):
        liegraph.read_g2o(3)
    with pytest.raises(liegraph.InvalidArgumentError,
                       match=r"add_outliers: count must be >= 0 \(got -1\)"):
        liegraph.add_outliers(liegraph.PoseGraph(pose, [[0, 1]], [pose[0]]),
                              -1)
    with pytest.raises(liegraph.InvalidArgumentError,
                       match="unknown value 'cube' for shape"):
        liegraph.generate(shape="cube")
    with pytest.raises(liegraph.InvalidArgumentError,
                       match="rotation_sigma must be > 0"):
        liegraph.generate(rotation_sigma=0)
