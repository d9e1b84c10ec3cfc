"""The page of scripts/view-graph.py / liegraph.view() in headless Chromium:
it draws (the screenshot has the layers' colours), fetches nothing, its
traces hold the graph's points and rejected edges, hovering five sampled
edges names each one with its file line and chi^2, and the buttons switch
states. Skips where chromium is absent (LIEGRAPH_BROWSER_TESTS=1
scripts/install-deps.sh installs it; scripts/test.sh does)."""
import os
import pathlib
import re
import time

import numpy as np
import pytest

import liegraph
from conftest import dataset, run, tool
from headless_chromium import HeadlessChromium, find_chromium

pytest.importorskip("plotly", reason="python3-plotly is not installed "
                    "(scripts/install-deps.sh installs it)")
if find_chromium() is None:
    pytest.skip("chromium is not installed (LIEGRAPH_BROWSER_TESTS=1 "
                "scripts/install-deps.sh installs it)", allow_module_level=True)

SOURCE_DIR = pathlib.Path(os.environ.get("LIEGRAPH_SOURCE_DIR",
                                         pathlib.Path(__file__).parents[2]))
PYTHON = "/usr/bin/python3"
WIDTH, HEIGHT = 1100, 750
KIND_NAMES = ("odometry", "loop closure", "rejected")
CLEAR = 14  # pixels around a hovered point that no other line may enter

# What the test asks of a drawn page: screen positions (the scene's own
# projection, as Plotly places its hover labels), the last hover, the label.
PROBE = r"""
window.probe = (function () {
  var gd = document.getElementById('liegraph-view');
  function xform(m, v) {
    var out = [0, 0, 0, 0];
    for (var i = 0; i < 4; ++i) for (var j = 0; j < 4; ++j) out[j] += m[4 * i + j] * v[i];
    return out;
  }
  var last = null, home = null;
  gd.on('plotly_hover', function (e) {
    var p = e.points[0];
    last = {curve: p.curveNumber, point: p.pointNumber, customdata: p.customdata};
  });
  return {
    // Screen pixels of data points [[x, y(, z)], ...]; in 3-D with their
    // clip coordinates' w (<= 0: behind the camera) and the scene's box.
    screen: function (points) {
      var layout = gd._fullLayout;
      if (layout.scene) {
        var scene = layout.scene._scene, ds = scene.dataScale, cam = scene.glplot.cameraParams;
        var r = scene.container.getBoundingClientRect();
        return points.map(function (v) {
          var p = xform(cam.projection, xform(cam.view, xform(cam.model,
              [v[0] * ds[0], v[1] * ds[1], v[2] * ds[2], 1])));
          return [p[0], p[1], p[3], r.left, r.top, r.width, r.height];
        });
      }
      var r = gd.getBoundingClientRect(), xa = layout.xaxis, ya = layout.yaxis;
      return points.map(function (v) {
        return [r.left + xa._offset + xa.l2p(v[0]), r.top + ya._offset + ya.l2p(v[1])];
      });
    },
    // Both ends of every segment the shown line traces draw: [[a, b], ...].
    segments: function () {
      var out = [];
      gd.data.forEach(function (t) {
        if (t.visible !== true || t.mode !== 'lines') return;
        for (var k = 1; k < t.x.length; ++k) {
          var a = [t.x[k - 1], t.y[k - 1], t.z ? t.z[k - 1] : 0];
          var b = [t.x[k], t.y[k], t.z ? t.z[k] : 0];
          if (a.concat(b).every(isFinite)) out.push([a, b]);
        }
      });
      return out;
    },
    reset: function () { last = null; Plotly.Fx.unhover(gd); },
    // Hides a layer as its legend entry would.
    hide: function (fill) {
      var traces = [];
      gd.data.forEach(function (t, i) { if (t.meta.fill === fill) traces.push(i); });
      if (!traces.length) return Promise.resolve();  // (none: restyle would take all)
      return Plotly.restyle(gd, {visible: 'legendonly'}, traces).then(function () {});
    },
    last: function () { return last; },
    label: function () {
      return Array.prototype.map.call(document.querySelectorAll('.hovertext'),
                                      function (n) { return n.textContent; }).join(' | ');
    },
    traces: function () {
      return gd.data.map(function (t) {
        var finite = 0;
        for (var k = 0; k < t.x.length; ++k) if (t.x[k] === t.x[k]) ++finite;
        return {name: t.name, type: t.type, meta: t.meta, visible: t.visible,
                points: t.x.length, finite: finite,
                customdata: t.meta.fill === 'edges' && t.meta.kind === 2 ? t.customdata : null};
      });
    },
    button: function (label) {
      var found = null;
      document.querySelectorAll('.updatemenu-button').forEach(function (b) {
        if (b.textContent === label) found = b.getBoundingClientRect();
      });
      return found && [found.left + found.width / 2, found.top + found.height / 2];
    },
    title: function () { return gd._fullLayout.title.text; },
    // Whether (x, y) is off the scene or within 10 pixels of the legend,
    // the buttons, the tool bar or the title, which would take the mouse.
    covered: function (x, y) {
      if (!(x > 10 && y > 10 && x < innerWidth - 10 && y < innerHeight - 10)) return true;
      return Array.prototype.some.call(
          document.querySelectorAll('.legend, .updatemenu-container, .modebar, .gtitle'),
          function (node) {
            var r = node.getBoundingClientRect();
            return x > r.left - 10 && x < r.right + 10 && y > r.top - 10 && y < r.bottom + 10;
          });
    },
    // Looks at data point p from `factor` times the first view's distance,
    // as a user zooms in on it.
    zoomTo: function (p, factor) {
      var scene = gd._fullLayout.scene;
      if (!home) {  // the scene as first drawn: its box and camera
        var ar = scene.aspectratio, eye = scene.camera.eye, center = scene.camera.center;
        home = {ranges: [scene.xaxis, scene.yaxis, scene.zaxis].map(function (ax) {
                  return ax.range.slice();
                }),
                aspect: [ar.x, ar.y, ar.z],
                d: [eye.x - center.x, eye.y - center.y, eye.z - center.z]};
      }
      var q = home.ranges.map(function (r, i) {
        return (p[i] - (r[0] + r[1]) / 2) / (r[1] - r[0]) * home.aspect[i];
      });
      return Plotly.relayout(gd, {
        'scene.camera.center': {x: q[0], y: q[1], z: q[2]},
        'scene.camera.eye': {x: q[0] + factor * home.d[0], y: q[1] + factor * home.d[1],
                             z: q[2] + factor * home.d[2]}
      }).then(function () {
        return new Promise(function (done) {
          requestAnimationFrame(function () { requestAnimationFrame(done); });
        });
      });
    }
  };
})();
"""


def open_page(browser, path):
    browser.open(path)
    drawn = browser.wait_for("document.body && (document.body.getAttribute("
                             "'data-liegraph-drawn-ms') || document.body.getAttribute("
                             "'data-liegraph-error'))", timeout=90)
    assert browser.evaluate("document.body.getAttribute('data-liegraph-error')") is None, drawn
    browser.evaluate(PROBE)
    return float(drawn)


def screenshot_colors(browser, path):
    """The share of the screenshot's pixels within 40 (per channel) of each
    of the layers' colours, and of pixels unlike the most common one."""
    import matplotlib.image
    browser.screenshot(str(path))
    pixels = (matplotlib.image.imread(str(path))[:, :, :3] * 255).reshape(-1, 3)
    values, counts = np.unique(pixels.astype(np.uint8), axis=0, return_counts=True)
    background = values[np.argmax(counts)]
    share = {"not background": np.mean(np.abs(pixels - background).max(axis=1) > 30)}
    for name, color in liegraph._view.COLORS.items():
        rgb = np.array([int(color[i:i + 2], 16) for i in (1, 3, 5)])
        share[name] = np.mean(np.abs(pixels - rgb).max(axis=1) < 40)
    return share


def pixels(clip):
    """Screen pixels from probe.screen()'s 3-D rows [x, y, w, left, top,
    width, height] (clip coordinates)."""
    x, y, w, left, top, width, height = np.asarray(clip, dtype=float).T
    return np.column_stack([left + (0.5 + 0.5 * x / w) * width,
                            top + (0.5 - 0.5 * y / w) * height])


def clipped_segments(clip_a, clip_b, near=1e-6):
    """The screen segments of 3-D segments given by their ends' clip
    coordinates, each cut where it passes behind the camera (w < near);
    NaN for those wholly behind."""
    a, b = np.array(clip_a, dtype=float), np.array(clip_b, dtype=float)
    for p, q in ((a, b), (b, a)):  # move an end behind the camera onto w = near
        behind = (p[:, 2] < near) & (q[:, 2] >= near)
        t = (near - p[behind, 2]) / (q[behind, 2] - p[behind, 2])
        p[behind, :3] += t[:, None] * (q[behind, :3] - p[behind, :3])
    gone = (a[:, 2] < near) & (b[:, 2] < near)
    a[gone, :3] = b[gone, :3] = np.nan
    return pixels(a), pixels(b)


def segment_distances(point, a, b):
    """Distances from `point` to the segments a[k] -> b[k] (pixels)."""
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", point - a, ab) / np.maximum((ab ** 2).sum(1), 1e-12), 0, 1)
    return np.linalg.norm(a + t[:, None] * ab - point, axis=1)


def expected_points(ends, edges):
    """The points _view.js makes for a list of edges: one more per line,
    lines apart by a gap point."""
    lines = 1 + int(np.count_nonzero(ends[edges[1:], 0] != ends[edges[:-1], 1]))
    return len(edges) + lines + (lines - 1), len(edges) + lines


def hover(browser, x, y):
    """Moves the mouse onto (x, y) (or, if nothing answers there, a pixel
    beside it: a 1-pixel line is drawn on either) and returns the hover
    label's text ("" if none)."""
    for dx, dy in ((0, 0), (1, 0), (0, 1), (-1, 0), (0, -1)):
        browser.evaluate("probe.reset()")
        browser.move_mouse(WIDTH - 2, HEIGHT - 2)  # away, so the next move is one
        browser.move_mouse(x + dx, y + dy)
        deadline = time.monotonic() + 2
        while time.monotonic() < deadline:
            label = browser.evaluate("probe.last() && probe.label()")
            if label:
                return label
            time.sleep(0.05)
    return ""


def make_page(folder, generate):
    """A graph with wrong loop closures (liegraph_generate `generate`), its
    robust solve, and the page the script makes of them, as a user makes
    them; the files' paths."""
    paths = {name: str(folder / name) for name in
             ("in.g2o", "truth.g2o", "solved.g2o", "summary.json", "page.html")}
    view = [PYTHON, str(SOURCE_DIR / "scripts" / "view-graph.py"), paths["in.g2o"],
            paths["solved.g2o"], f"--outliers={paths['summary.json']}", "-o", paths["page.html"]]
    if "--shape" in " ".join(generate):  # a generated truth
        view.append(f"--ground_truth={paths['truth.g2o']}")
    for command in (
            [tool("liegraph_generate"), *generate, f"--output={paths['in.g2o']}",
             f"--ground_truth={paths['truth.g2o']}"],
            [tool("liegraph_solve"), f"--input={paths['in.g2o']}", "--robust=gnc_tls", "--quiet",
             f"--output={paths['solved.g2o']}", f"--summary_json={paths['summary.json']}"],
            view):
        result = run(command)
        assert result.returncode == 0, result.stderr
    return paths


def check_3d_page(paths, screenshot, zoom):
    """Opens the page of make_page() and checks what it shows; returns when
    it was drawn (ms after navigation start)."""
    import json
    graph = liegraph.read_g2o(paths["in.g2o"])
    solved = liegraph.read_g2o(paths["solved.g2o"])
    summary = json.load(open(paths["summary.json"]))
    rejected = {(int(a), int(b), int(line)) for a, b, line, _ in summary["outlier_edges"]}
    assert rejected, "the robust solve rejected nothing: no test of the rejected layer"
    with HeadlessChromium(WIDTH, HEIGHT) as browser:
        drawn_ms = open_page(browser, paths["page.html"])
        # Offline: the page itself and plotly's inline data: images only.
        assert all(u.startswith(("file:", "data:")) for u in browser.requested_urls()), \
            browser.requested_urls()
        assert not browser.console_errors()
        share = screenshot_colors(browser, screenshot)
        assert share["not background"] > 0.05, share
        assert share["trajectory"] > 0.002 and share["outlier"] > 0.0005, share

        # The traces: the solution's, one per layer, with the graph's points.
        traces = browser.evaluate("probe.traces()")
        shown = [t for t in traces if t["visible"] is True]
        assert shown and all(t["meta"]["state"] == 1 for t in shown)
        ends, kinds = graph.edge_indices, np.full(graph.num_edges, 1)
        kinds[np.abs(graph.edges[:, 0] - graph.edges[:, 1]) == 1] = 0
        lines = graph.edge_lines
        is_rejected = np.array([(a, b, l) in rejected for (a, b), l in
                                zip(graph.edges.tolist(), lines.tolist())])
        kinds[is_rejected] = 2
        for trace in (t for t in shown if t["meta"]["fill"] == "edges"):
            edges = np.flatnonzero(kinds == trace["meta"]["kind"])
            assert (trace["points"], trace["finite"]) == expected_points(ends, edges), trace["name"]
        for trace in (t for t in shown if t["meta"]["fill"] == "truth"):
            assert trace["points"] == graph.num_vertices
        # The rejected edges, as the page names them on hover.
        rejected_trace = next(t for t in shown if t["meta"].get("kind") == 2)
        named = set()
        for row in rejected_trace["customdata"]:
            for m in re.finditer(r"edge (\d+) → (\d+), line (\d+)", row[1] if row else ""):
                named.add(tuple(int(v) for v in m.groups()))
        assert named == rejected

        # Hover five edges (two rejected, two closures, one odometry), zoomed
        # in on each as a user would, at points of its first half (which
        # name its first pose) where no other line drawn passes within CLEAR
        # pixels, more than the 10 of Plotly's picking:
        # the label names the pose, the edge, its file line and its chi^2.
        # SwiftShader's picking now and then finds nothing on a pixel a line
        # covers: other points of the edge are tried, and an edge where none
        # answers is counted, not failed.
        # The ground truth, which hugs the odometry, hidden from the legend.
        positions = solved.poses[:, :3]
        chi2 = liegraph.edge_chi2(graph, solved.poses)
        browser.evaluate("probe.hide('truth')", await_promise=True)
        drawn = np.array(browser.evaluate("probe.segments()"))  # (S, 2, 3)
        # Of a layer a solve left too few edges in (gnc_tls may reject every
        # closure), the others make up the five.
        wanted = {2: 2, 1: 2, 0: 1}
        for kind in (2, 1, 0):
            short = wanted[kind] - min(wanted[kind], int(np.count_nonzero(kinds == kind)))
            wanted[kind] -= short
            wanted[int(np.argmax(np.bincount(kinds, minlength=3)))] += short
        checked, silent, tries = [], [], 0
        for e in np.random.default_rng(3).permutation(graph.num_edges):
            if not wanted.get(kinds[e]) or tries == 150:
                continue
            tries += 1
            own = positions[ends[e]]
            browser.evaluate(f"probe.zoomTo({(0.75 * own[0] + 0.25 * own[1]).tolist()}, {zoom})",
                             await_promise=True)
            clip = np.array(browser.evaluate(f"probe.screen({drawn.reshape(-1, 3).tolist()})"))
            a, b = clipped_segments(clip[0::2], clip[1::2])
            # The edge's own segment (drawn in float32) is no obstacle.
            mine = np.all(np.abs(drawn - own).max(axis=2) < 1e-4 * (1 + np.abs(own).max()), axis=1)
            ends_on_screen = pixels(browser.evaluate(f"probe.screen({own.tolist()})"))
            if not np.linalg.norm(ends_on_screen[1] - ends_on_screen[0]) >= 12:
                continue
            label, tried = "", 0
            for t in (0.25, 0.35, 0.15, 0.42):
                point = (1 - t) * own[0] + t * own[1]
                target = pixels(browser.evaluate(f"probe.screen([{point.tolist()}])"))[0]
                others = segment_distances(target, a, b)
                others[mine] = np.inf
                if (np.nanmin(others) < CLEAR
                        or browser.evaluate(f"probe.covered({target[0]}, {target[1]})")):
                    continue
                tried += 1
                label = hover(browser, *target)
                if label:
                    break
            if not tried:
                continue
            (first, second), line = graph.edges[e], lines[e]
            if not label:
                silent.append((first, second))
                continue
            assert f"pose {first}:" in label, (e, label)
            assert f"edge {first} → {second}, line {line}" in label, (e, label)
            shown_chi2 = re.search(rf"edge {first} → {second}, line {line}χ² ([-0-9.e+]+)",
                                   label)
            assert shown_chi2 and float(shown_chi2.group(1)) == pytest.approx(chi2[e], rel=1e-3)
            wanted[kinds[e]] -= 1
            checked.append(e)
            print(f"hovered edge {first} -> {second} (line {line}, {KIND_NAMES[kinds[e]]}) "
                  f"after {tries} tries: {label!r}")
        assert len(silent) <= 2, f"no hover label on edges {silent}"
        assert len(checked) == 5, f"found only {len(checked)} edges clear to hover: {wanted}"

        # The buttons: the start alone, then both (the start faint).
        browser.evaluate("probe.reset()")
        for label, states, title in (("start", {0}, "start ("), ("both", {0, 1}, "solved: ")):
            x, y = browser.evaluate(f"probe.button('{label}')")
            browser.page("Input.dispatchMouseEvent", type="mousePressed", x=x, y=y,
                         button="left", clickCount=1)
            browser.page("Input.dispatchMouseEvent", type="mouseReleased", x=x, y=y,
                         button="left", clickCount=1)
            browser.wait_for(f"probe.title().indexOf('{title}') >= 0", timeout=20)
            shown = {t["meta"]["state"] for t in browser.evaluate("probe.traces()")
                     if t["visible"] is True}
            assert shown == states, label
    return drawn_ms


def test_the_3d_page_draws_offline_and_holds_the_graph(tmp_path):
    paths = make_page(tmp_path, ["--shape=grid", "--poses=125", "--outlier_ratio=0.1",
                                 "--seed=6"])
    drawn_ms = check_3d_page(paths, tmp_path / "page.png", zoom=0.4)
    print(f"generated grid: drawn {drawn_ms:.0f} ms after navigation start")


def test_sphere2500_with_wrong_closures(tmp_path):
    """The issue's target: sphere2500 with 100 wrong closures added, solved
    with gnc_tls (its truth is unknown: no ground truth layer)."""
    paths = make_page(tmp_path, [f"--input={dataset('sphere2500.g2o')}", "--add_outliers=100",
                                 "--seed=3"])
    drawn_ms = check_3d_page(paths, tmp_path / "page.png", zoom=0.05)
    print(f"sphere2500: drawn {drawn_ms:.0f} ms after navigation start")


def test_the_2d_page_hovers_its_markers(tmp_path):
    graph, truth = liegraph.generate(shape="manhattan", poses=150, seed=5, outlier_ratio=0.1)
    report = liegraph.solve(graph, robust="gnc_tls")
    path = tmp_path / "planar.html"
    liegraph.view(graph, report, ground_truth=truth, output=path)
    chi2 = liegraph.edge_chi2(graph, report.poses)
    with HeadlessChromium(WIDTH, HEIGHT) as browser:
        open_page(browser, path)
        share = screenshot_colors(browser, tmp_path / "planar.png")
        assert share["not background"] > 0.02 and share["trajectory"] > 0.002, share
        traces = [t for t in browser.evaluate("probe.traces()") if t["visible"] is True]
        poses = next(t for t in traces if t["meta"]["fill"] == "poses")
        assert poses["points"] == graph.num_vertices
        midpoints = [t for t in traces if t["meta"]["fill"] == "midpoints"]
        assert sum(t["points"] for t in midpoints) == graph.num_edges
        # Hover the midpoints of the edges clear of every other marker.
        positions = report.poses[:, :2]
        mid = 0.5 * (positions[graph.edge_indices[:, 0]] + positions[graph.edge_indices[:, 1]])
        markers = np.vstack([positions, mid])
        screen = np.array(browser.evaluate(f"probe.screen({markers.tolist()})"))
        checked = 0
        for e in np.argsort(-chi2):  # the worst edges first
            target = screen[graph.num_vertices + e]
            distance = np.linalg.norm(screen - target, axis=1)
            distance[graph.num_vertices + e] = np.inf
            if distance.min() < 10:
                continue
            label = hover(browser, *target)
            (first, second), line = graph.edges[e], graph.edge_lines[e]
            where = f"line {line}" if line else "made in code"
            assert f"edge {first} → {second}, {where}" in label, (e, label)
            checked += 1
            if checked == 3:
                break
        assert checked == 3
