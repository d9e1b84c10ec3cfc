"""liegraph.view() and its per-edge chi^2: the chi^2 of every edge sums to
g2o_chi2(); the page is one offline file whose data are the graph's (poses,
edges by kind, the rejected edges, the thinning); bad arguments raise
naming them. The page in a browser: test_view_browser.py."""
import base64
import json
import re

import numpy as np
import pytest

import liegraph

plotly = pytest.importorskip("plotly", reason="python3-plotly is not installed "
                             "(scripts/install-deps.sh installs it)")

DTYPES = {"f4": "<f4", "f8": "<f8", "i4": "<i4", "u1": "u1"}


def page_data(html):
    """The page's #liegraph-data, its typed arrays decoded to numpy."""
    match = re.search(r'<script type="application/json" id="liegraph-data">(.*?)</script>',
                      html, re.S)
    assert match, "no #liegraph-data in the page"

    def decoded(value):
        if isinstance(value, dict) and set(value) == {"dtype", "shape", "b64"}:
            array = np.frombuffer(base64.b64decode(value["b64"]), DTYPES[value["dtype"]])
            return array.reshape(value["shape"])
        if isinstance(value, dict):
            return {k: decoded(v) for k, v in value.items()}
        if isinstance(value, list):
            return [decoded(v) for v in value]
        return value

    return decoded(json.loads(match.group(1)))


@pytest.fixture(scope="module")
def robust():
    """A 3-D grid with wrong closures and its robust solve."""
    graph, truth, labels = liegraph.generate(shape="grid", poses=216, seed=4,
                                             outlier_ratio=0.15, labels=True)
    return graph, truth, liegraph.solve(graph, robust="gnc_tls")


@pytest.mark.parametrize("shape", ["sphere", "grid", "manhattan", "city"])
def test_the_chi2_of_the_edges_sums_to_g2o_chi2(shape):
    graph, truth = liegraph.generate(shape=shape, poses=300, seed=2, outlier_ratio=0.1)
    for poses in (None, truth.poses):
        chi2 = liegraph.edge_chi2(graph, poses)
        assert chi2.shape == (graph.num_edges,) and np.all(chi2 >= 0)
        np.testing.assert_allclose(chi2.sum(), liegraph.g2o_chi2(graph, poses), rtol=1e-12)
    if graph.dimension == 3:  # measuring the poses exactly: every error is zero
        g = liegraph.se3.from_pose(truth.poses)
        ends = graph.edge_indices
        exact = liegraph.se3.to_pose(np.linalg.inv(g[ends[:, 0]]) @ g[ends[:, 1]])
        exact_graph = liegraph.PoseGraph(truth.poses, graph.edges, exact, ids=graph.ids)
        np.testing.assert_allclose(liegraph.edge_errors(exact_graph), 0, atol=1e-9)


def test_edge_errors_are_g2os_error_vectors():
    # One edge, by hand: Z = identity, g_j = a 0.2 rad turn about z and 1 m
    # along x; e = [t; vec(q)] = [1 0 0; 0 0 sin(0.1)].
    q = [0, 0, np.sin(0.1), np.cos(0.1)]
    graph = liegraph.PoseGraph([[0, 0, 0, 0, 0, 0, 1], [1, 0, 0, *q]], [[0, 1]],
                               [[0, 0, 0, 0, 0, 0, 1]], [np.diag([1, 2, 3, 4, 5, 6.0])])
    np.testing.assert_allclose(liegraph.edge_errors(graph),
                               [[1, 0, 0, 0, 0, np.sin(0.1)]], atol=1e-15)
    np.testing.assert_allclose(liegraph.edge_chi2(graph), [1 + 6 * np.sin(0.1) ** 2])
    # Planar: the angle is wrapped into (-pi, pi].
    planar = liegraph.PoseGraph2D([[0, 0, 3.0], [0, 0, -3.0]], [[0, 1]], [[0, 0, 0]])
    np.testing.assert_allclose(liegraph.edge_errors(planar)[0], [0, 0, 2 * np.pi - 6])


def test_the_page_carries_the_graph_and_its_rejected_edges(robust, tmp_path):
    graph, truth, report = robust
    path = tmp_path / "graph.html"
    html = liegraph.view(graph, report, ground_truth=truth, axes_every=10, output=path)
    assert path.read_text(encoding="utf-8") == html
    assert [p.name for p in tmp_path.iterdir()] == ["graph.html"]  # no temporary left
    # Offline: plotly.js inside, nothing fetched.
    assert html.startswith("<!DOCTYPE html>") and "plotly.js v" in html
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=", html)
    data = page_data(html)
    m = graph.num_edges
    np.testing.assert_array_equal(data["ids"], graph.ids)
    np.testing.assert_array_equal(data["edges"], graph.edge_indices)
    rejected = np.flatnonzero(data["kinds"] == 2)
    np.testing.assert_array_equal(rejected, report.outlier_edge_indices)
    odometry = np.abs(graph.edges[:, 0] - graph.edges[:, 1]) == 1
    np.testing.assert_array_equal(data["kinds"] != 2, ~np.isin(np.arange(m), rejected))
    np.testing.assert_array_equal(data["kinds"][~np.isin(np.arange(m), rejected)] == 0,
                                  odometry[~np.isin(np.arange(m), rejected)])
    np.testing.assert_allclose(data["weights"], report.edge_weights, rtol=1e-6)
    start, solved = data["states"]
    np.testing.assert_allclose(start["positions"], graph.poses[:, :3], rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(solved["positions"], report.poses[:, :3], rtol=1e-6, atol=1e-5)
    np.testing.assert_allclose(solved["chi2"], liegraph.edge_chi2(graph, report.poses),
                               rtol=1e-6)
    assert solved["chi2_total"] == pytest.approx(report.g2o_chi2_final, rel=1e-9)
    assert f"{report.g2o_chi2_final:.6g}" in solved["summary"]
    assert "ATE" in solved["summary"] and len(solved["axes"]) == 3
    # Small: nothing thinned; every edge drawn in its layer (None: all).
    assert data["drawn_edges"] == [None, None, None] and data["odometry_rows"] is None
    assert solved["truth"].shape == (graph.num_vertices, 3)
    np.testing.assert_array_equal(data["lines"], 0)  # made in code: no file lines
    names = [t["name"] for t in data["figure"]["data"]]
    assert f"rejected by the robust solve ({len(rejected)})" in names
    # 3-D: the lines are hovered, one trace per layer and state.
    assert {t["type"] for t in data["figure"]["data"]} == {"scatter3d"}
    assert sum(t["meta"]["fill"] == "edges" for t in data["figure"]["data"]) == 2 * 3


def test_outliers_from_a_summary_equal_those_from_the_report(robust, tmp_path):
    graph, _, report = robust
    path = tmp_path / "in.g2o"
    liegraph.write_g2o(graph, path)
    from_file = liegraph.read_g2o(path)
    rows = [[int(a), int(b), int(line), 0.0] for (a, b), line in
            zip(from_file.edges[report.outlier_edge_indices],
                from_file.edge_lines[report.outlier_edge_indices])]
    summary = tmp_path / "summary.json"
    summary.write_text(json.dumps({"outlier_edges": rows}))
    data = page_data(liegraph.view(path, outliers=summary))
    assert data["lines"] == {"first": from_file.edge_lines[0]}  # one edge a line
    np.testing.assert_array_equal(np.flatnonzero(data["kinds"] == 2),
                                  report.outlier_edge_indices)
    assert data["weights"] is None and data["outliers_known"]
    mask = np.zeros(graph.num_edges, dtype=bool)
    mask[report.outlier_edge_indices] = True
    assert page_data(liegraph.view(graph, outliers=mask))["kinds"].tolist() == \
        data["kinds"].tolist()


def test_large_layers_are_thinned_and_say_so():
    graph, _ = liegraph.generate(shape="grid", poses=1000, seed=1)
    data = page_data(liegraph.view(graph, max_edges=100))
    closures = np.flatnonzero(data["kinds"] == 1)
    step = -(-len(closures) // 100)
    np.testing.assert_array_equal(data["drawn_edges"][1], closures[::step])
    # The odometry: one line through every k-th pose (and each line's last).
    rows = data["odometry_rows"]
    assert 100 <= len(rows) <= 110 and rows[0] == 0 and rows[-1] == 999
    names = [t["name"] for t in data["figure"]["data"] if t["meta"]["fill"] == "edges"]
    assert f"loop closures ({len(closures)}; {len(closures[::step])} drawn)" in names


def test_a_planar_graph_is_drawn_in_2d_with_hover_markers():
    graph, truth = liegraph.generate(shape="manhattan", poses=500, seed=3, outlier_ratio=0.1)
    report = liegraph.solve(graph, robust="gnc_tls")
    data = page_data(liegraph.view(graph, report, ground_truth=truth, color_by="residual",
                                   max_edges=200))
    types = {(t["meta"]["fill"], t["type"]) for t in data["figure"]["data"]}
    assert ("edges", "scatter") in types and ("midpoints", "scattergl") in types
    assert data["states"][0]["positions"].shape == (500, 2)
    assert len(data["marker_poses"]) <= 200
    assert all(len(m) <= max(200, len(report.outlier_edge_indices)) for m in data["marker_edges"])
    np.testing.assert_array_equal(data["marker_edges"][2], report.outlier_edge_indices)


def test_bad_arguments_raise_naming_them(robust, tmp_path):
    graph, truth, _ = robust
    with pytest.raises(ValueError, match="color_by must be 'kind' or 'residual'"):
        liegraph.view(graph, color_by="weight")
    with pytest.raises(ValueError, match="max_edges must be >= 1"):
        liegraph.view(graph, max_edges=0)
    with pytest.raises(ValueError, match=r"outliers as a mask must have shape \(\d+,\)"):
        liegraph.view(graph, outliers=np.zeros(3, dtype=bool))
    with pytest.raises(ValueError, match="edge index out of range"):
        liegraph.view(graph, outliers=[graph.num_edges])
    with pytest.raises(TypeError, match="solved must be a PoseGraph"):
        liegraph.view(graph, 42)
    other, _ = liegraph.generate(shape="grid", poses=100, seed=1)
    with pytest.raises(ValueError, match="its vertices are not those of"):
        liegraph.view(graph, other)
    plain = tmp_path / "plain.json"
    plain.write_text("{}")
    with pytest.raises(ValueError, match=f"{plain}: no \"outlier_edges\""):
        liegraph.view(graph, outliers=plain)
    with pytest.raises(liegraph.InvalidInputError, match="absent.g2o: cannot open"):
        liegraph.view(str(tmp_path / "absent.g2o"))
    with pytest.raises(OSError):
        liegraph.view(graph, output=tmp_path / "no" / "such" / "folder.html")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plain.json"]
