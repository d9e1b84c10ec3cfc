"""liegraph.view(): one self-contained HTML page to explore a pose graph.

The page draws the trajectory before and (given `solved`) after a solve, in
3-D (2-D for a planar graph), with plotly.js, which it embeds: it opens
offline in any browser. Odometry, loop closures, the edges a robust solve
rejected and the aligned ground truth are layers of their own (click the
legend to hide one); buttons switch between the start, the solution and
both. Hovering shows a pose's id and position and the edges that meet there
(3-D: hover the lines; 2-D: the markers at the poses and at the edges'
midpoints): each edge's ids, file line, g2o chi^2 (= |r|^2, r its whitened
g2o residual), share of the total chi^2, and GNC weight or inlier flag.

Large graphs stay responsive because the page carries the graph, not the
drawing: each state's positions once (float32), the edges as vertex-row
pairs (int32), the per-edge chi^2 (float32), base64-encoded. The page's
script (_view.js) makes one line per layer from them: an edge that starts
where the previous one ended continues the line (a chain of odometry is
one point per pose), others start after a gap. Loop closures beyond
`max_edges` (default 20 000) per state are thinned to every k-th edge (the
legend says how many are drawn), the ground truth's line to at most
`max_edges` poses, and in 3-D the odometry's line too (every k-th pose);
rejected edges are always drawn whole. Only the shown state's traces are
made at first. docs/view.md has the measurements.

Needs plotly (Debian: python3-plotly); the rest is liegraph and numpy.
"""
import base64
import json
import math
import os
import tempfile

import numpy as np

from . import _liegraph

# scripts/plot_style.py's EDGE_COLORS (matplotlib's tab:blue, tab:gray,
# tab:red, black), so that a page and a plot-graph.py picture agree;
# colors= overrides them.
COLORS = {
    "trajectory": "#1f77b4",
    "loop closure": "#7f7f7f",
    "outlier": "#d62728",
    "ground truth": "#000000",
}
KINDS = ("trajectory", "loop closure", "outlier")  # codes 0, 1, 2 in the page
LAYER_NAMES = {
    "trajectory": "odometry",
    "loop closure": "loop closures",
    "outlier": "rejected by the robust solve",
}
AXIS_COLORS = ("#ff7f0e", "#2ca02c", "#9467bd")  # a pose's x, y, z axes (not an edge colour)
DEFAULT_MAX_EDGES = 20_000


def _is_path(value):
    return isinstance(value, (str, os.PathLike))


def _as_graph(value, what):
    if _is_path(value):
        return _liegraph.read_g2o(value)
    if isinstance(value, (_liegraph.PoseGraph, _liegraph.PoseGraph2D)):
        return value
    raise TypeError(f"view: {what} must be a PoseGraph, a PoseGraph2D or a "
                    f"g2o path (got {type(value).__name__})")


def _name(graph, path):
    return os.fspath(path) if _is_path(path) else (graph.source or "graph")


def _rigid_inverse(T):
    """Inverses of (M, 4, 4) rigid motions: (R^T, -R^T t)."""
    inverse = np.zeros_like(T)
    rt = np.swapaxes(T[:, :3, :3], 1, 2)
    inverse[:, :3, :3] = rt
    inverse[:, :3, 3] = -np.einsum("mij,mj->mi", rt, T[:, :3, 3])
    inverse[:, 3, 3] = 1.0
    return inverse


def _wrap(angle):
    """Angles in (-pi, pi]."""
    return np.pi - np.mod(np.pi - angle, 2.0 * np.pi)


def edge_errors(graph, poses=None):
    """g2o's error vector of every edge (M, 6) or (M, 3), at `poses` (N, P)
    or the graph's own: EdgeSE3's [t(E); vec(q(E))] with w >= 0, EdgeSE2's
    [t(E); theta(E)], E = Z^-1 g_i^-1 g_j. The group arithmetic is
    liegraph.se3's."""
    poses = graph.poses if poses is None else np.asarray(poses, dtype=float)
    ends = graph.edge_indices
    if graph.dimension == 3:
        gi = _liegraph.se3.from_pose(poses[ends[:, 0]])
        gj = _liegraph.se3.from_pose(poses[ends[:, 1]])
        z = _liegraph.se3.from_pose(graph.measurements)
        error_motion = _rigid_inverse(z) @ _rigid_inverse(gi) @ gj
        # to_pose makes w >= 0, as g2o's error does.
        return _liegraph.se3.to_pose(error_motion)[:, :6]
    pi, pj, z = poses[ends[:, 0]], poses[ends[:, 1]], graph.measurements

    def rotate(angle, v):  # R(angle) v, row by row
        c, s = np.cos(angle), np.sin(angle)
        return np.stack([c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1]],
                        axis=1)

    relative = rotate(-pi[:, 2], pj[:, :2] - pi[:, :2])  # t(g_i^-1 g_j)
    t = rotate(-z[:, 2], relative - z[:, :2])
    theta = _wrap(_wrap(pj[:, 2] - pi[:, 2]) - z[:, 2])
    return np.column_stack([t, theta])


def edge_chi2(graph, poses=None):
    """g2o's chi^2 e^T Omega e of every edge (M,), at `poses` or the graph's
    own: |r|^2 of its whitened g2o residual; the sum is g2o_chi2()."""
    e = edge_errors(graph, poses)
    return np.einsum("mi,mij,mj->m", e, graph.information, e)


def _aligned(points, reference):
    """`points` moved by the rotation and translation that best fit them onto
    `reference` (least squares, Horn / Umeyama without scale)."""
    mean_p, mean_r = points.mean(axis=0), reference.mean(axis=0)
    u, _, vt = np.linalg.svd((reference - mean_r).T @ (points - mean_p))
    signs = np.ones(points.shape[1])
    signs[-1] = np.sign(np.linalg.det(u @ vt)) or 1.0
    return (points - mean_p) @ (u @ np.diag(signs) @ vt).T + mean_r


def _positions(graph, poses):
    return poses[:, :3] if graph.dimension == 3 else poses[:, :2]


def _rows_by_id(graph, other, what):
    """The row of `other` for each vertex of `graph`, matched by id."""
    order = np.argsort(other.ids, kind="stable")
    at = np.searchsorted(other.ids, graph.ids, sorter=order)
    at = np.minimum(at, len(order) - 1)
    rows = order[at]
    if len(rows) and np.any(other.ids[rows] != graph.ids):
        missing = graph.ids[other.ids[rows] != graph.ids][0]
        raise ValueError(f"{what}: lacks vertex {missing} of the graph")
    return rows


def _read_summary(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as error:
        raise OSError(error.errno, f"cannot open: {error.strerror}",
                      os.fspath(path)) from None
    except json.JSONDecodeError as error:
        raise ValueError(
            f"{os.fspath(path)}:{error.lineno}: not JSON: {error.msg}") from None


def _outlier_mask(graph, outliers):
    """A bool (M,) from edge indices, a bool mask, or the --summary_json of a
    robust solve (a dict or its path: rows [from, to, line, weight])."""
    m = graph.num_edges
    if _is_path(outliers) or isinstance(outliers, dict):
        where = os.fspath(outliers) if _is_path(outliers) else "outliers"
        summary = _read_summary(outliers) if _is_path(outliers) else outliers
        if "outlier_edges" not in summary:
            raise ValueError(
                f"{where}: no \"outlier_edges\": not the --summary_json of a "
                "robust solve (liegraph_solve --robust=gnc_tls)")
        # A row names its edge by ids and file line (0: made in code).
        rows = {(int(r[0]), int(r[1]), int(r[2])) for r in summary["outlier_edges"]}
        keys = [(a, b, line) for (a, b), line in
                zip(graph.edges.tolist(), graph.edge_lines.tolist())]
        mask = np.array([key in rows for key in keys], dtype=bool)
        missing = rows - set(keys)
        if missing:
            raise ValueError(
                f"{where}: {len(missing)} of its {len(rows)} outlier edges (first "
                f"{min(missing)}: from, to, line) are not edges of the graph: the "
                "summary of another graph")
        return mask
    values = np.asarray(outliers)
    if values.dtype == bool:
        if values.shape != (m,):
            raise ValueError(f"view: outliers as a mask must have shape ({m},) "
                             f"(got {values.shape})")
        return values
    indices = values.astype(np.int64).ravel()
    if len(indices) and (indices.min() < 0 or indices.max() >= m):
        raise ValueError(f"view: outliers: edge index out of range 0..{m - 1}")
    mask = np.zeros(m, dtype=bool)
    mask[indices] = True
    return mask


def _kinds(graph, outlier_mask):
    ends = graph.edges
    kinds = np.where(np.abs(ends[:, 0] - ends[:, 1]) == 1, 0, 1).astype(np.uint8)
    if outlier_mask is not None:
        kinds[outlier_mask] = 2
    return kinds


def _every_kth(indices, cap):
    if len(indices) <= cap:
        return indices
    return indices[::math.ceil(len(indices) / cap)]


def _thinned_line(ends, edges, cap):
    """The vertex rows of the lines `edges` make (in order: an edge that
    starts where the previous one ended continues its line; -1 between
    lines), keeping every k-th vertex of each line and its last, so that at
    most about `cap` remain; and k."""
    starts = np.flatnonzero(np.r_[True, ends[edges[1:], 0] != ends[edges[:-1], 1]])
    total = len(edges) + len(starts)
    step = max(1, math.ceil(total / cap))
    rows = []
    for first, last in zip(starts, np.r_[starts[1:], len(edges)]):
        line = np.r_[ends[edges[first], 0], ends[edges[first:last], 1]]
        keep = line[::step]
        if (len(line) - 1) % step:
            keep = np.r_[keep, line[-1]]
        rows.extend(keep.tolist() + [-1])
    return np.array(rows[:-1], dtype=np.int64), step


def _axes_tips(graph, poses, rows, length):
    """The tip of each axis (x, y[, z]) of the poses `rows`: (D, K, D)."""
    if graph.dimension == 3:
        rotations = _liegraph.so3.from_quaternion(poses[rows, 3:7])
        base = poses[rows, :3]
        return [base + length * rotations[:, :, a] for a in range(3)]
    c, s = np.cos(poses[rows, 2]), np.sin(poses[rows, 2])
    base = poses[rows, :2]
    return [base + length * np.column_stack([c, s]),
            base + length * np.column_stack([-s, c])]


def _typed(array, dtype):
    """A numpy array as the page reads it: {dtype, shape, b64} (little-endian)."""
    data = np.ascontiguousarray(array, dtype=np.dtype(dtype).newbyteorder("<"))
    return {"dtype": {"float32": "f4", "int32": "i4", "uint8": "u1",
                      "float64": "f8"}[np.dtype(dtype).name],
            "shape": list(data.shape),
            "b64": base64.b64encode(data.tobytes()).decode("ascii")}


def _lines(lines):
    """The edges' file lines as the page reads them: {"first": l} when they
    are l, l+1, ... (a file's edges one a line), else the array."""
    if len(lines) and lines[0] > 0 and np.all(np.diff(lines) == 1):
        return {"first": int(lines[0])}
    return _typed(lines, np.int32)


def _short(name, width=60):
    name = os.path.basename(name) if os.path.exists(name) else name
    return name if len(name) <= width else name[:width - 1] + "…"


def _state_summary(label, name, graph, poses, chi2, truth, rejected):
    """The state's line under the heading, and a brief one (no file name)."""
    costs = f"g2o χ² {chi2.sum():.6g}"
    if rejected is not None:
        costs += f" ({chi2[~rejected].sum():.6g} without the rejected edges)"
    if truth is not None:
        errors = _liegraph.trajectory_errors(graph.with_poses(poses), truth)
        costs += (f", ATE {errors['ate_rmse_m']:.4g} m / "
                  f"{errors['rotation_rmse_deg']:.3g}°")
    return f"{label} ({_short(name, 40)}): {costs}", f"{label}: {costs}"


def _faint(color, amount):
    """`color` (#rrggbb) mixed with white: an opaque light shade (WebGL draws
    opaque lines much faster than transparent ones)."""
    rgb = [int(color[i:i + 2], 16) for i in (1, 3, 5)]
    return "#" + "".join(f"{round(255 - (255 - c) * amount):02x}" for c in rgb)


def _figure(dimension, n_states, counts, drawn_counts, colors, color_by, has_truth,
            axes_every, residual_range):
    """The traces (no data yet: _view.js fills them) and the layout, through
    plotly's graph objects, which check every property."""
    import plotly.graph_objects as go

    three_d = dimension == 3
    # 2-D: lines in SVG (plotly simplifies a long path to the pixels it
    # covers, far cheaper than WebGL's lines here), hover markers in WebGL.
    line_type = go.Scatter3d if three_d else go.Scatter
    marker_type = go.Scatter3d if three_d else go.Scattergl
    xyz = "%{x:.4g}, %{y:.4g}" + (", %{z:.4g}" if three_d else "")
    scale = {"colorscale": "Viridis", "cmin": residual_range[0], "cmax": residual_range[1],
             "colorbar": {"title": {"text": "log10 χ²"}, "len": 0.5}}
    residual = color_by == "residual"
    traces = []
    for s in range(n_states):
        base = {"state": s}
        # Drawn in this order: closures under odometry, rejected on top.
        for k in (1, 0, 2):
            if not counts[k]:
                continue
            kind = KINDS[k]
            name = f"{LAYER_NAMES[kind]} ({counts[k]}"
            if drawn_counts[k] < counts[k]:
                name += f"; {drawn_counts[k]} drawn"
            line = {"color": _faint(colors[kind], 0.45) if k == 1 else colors[kind],
                    "width": 1 if k == 1 else 2}
            if residual and k != 2 and three_d:
                line.update(scale, showscale=(k == 0 or not counts[0]))
            # 3-D: hovering a line shows its nearest pose and the edges that
            # meet there; 2-D (scattergl lines cannot be hovered): markers at
            # the edges' midpoints.
            hover = ({"hovertemplate": "pose %{customdata[0]}: " + xyz +
                      "<br>%{customdata[1]}<extra>%{fullData.name}</extra>"}
                     if three_d else {"hoverinfo": "skip"})
            traces.append(line_type(
                mode="lines", name=name + ")", legendgroup=kind, line=line,
                connectgaps=False, **hover,
                meta=dict(base, fill="edges", kind=k, legend=True, opacity=1.0,
                          hover=three_d)))
        if has_truth:
            traces.append(line_type(
                mode="lines", name="ground truth (aligned)", legendgroup="ground truth",
                line={"color": colors["ground truth"], "width": 1}, hoverinfo="skip",
                connectgaps=False, meta=dict(base, fill="truth", legend=True, opacity=1.0)))
        if axes_every:
            for a, color in enumerate(AXIS_COLORS[:dimension]):
                traces.append(line_type(
                    mode="lines", name=f"pose axes, every {axes_every} poses "
                    f"(x orange, y green{', z purple' if three_d else ''})",
                    legendgroup="axes", showlegend=(a == 0),
                    line={"color": color, "width": 2}, hoverinfo="skip", connectgaps=False,
                    meta=dict(base, fill="axis", axis=a, legend=(a == 0), opacity=1.0)))
        if three_d:
            continue
        traces.append(marker_type(
            mode="markers", name="poses", legendgroup="poses",
            marker={"size": 3, "color": colors["trajectory"]},
            hovertemplate="pose %{customdata}: " + xyz + "<extra></extra>",
            meta=dict(base, fill="poses", legend=True, opacity=1.0)))
        for k in (1, 0, 2):
            if not counts[k]:
                continue
            kind = KINDS[k]
            marker = {"size": 5 if k == 2 else 4, "color": colors[kind]}
            if residual and k != 2:
                marker.update(scale, showscale=(k == 0 or not counts[0]))
            traces.append(marker_type(
                mode="markers", name=LAYER_NAMES[kind], legendgroup=kind, showlegend=False,
                marker=marker, hovertemplate="%{customdata}<extra>%{fullData.name}</extra>",
                meta=dict(base, fill="midpoints", kind=k, legend=False, opacity=1.0,
                          residual=residual and k != 2)))
    axis = {"showspikes": False}
    layout = {"hovermode": "closest", "margin": {"l": 0, "r": 0, "t": 64, "b": 0},
              "legend": {"itemsizing": "constant", "x": 0.01, "xanchor": "left",
                         "y": 0.93, "yanchor": "top", "bgcolor": "rgba(255,255,255,0.7)"},
              "font": {"size": 12}}
    if three_d:
        layout["scene"] = {"aspectmode": "data",
                           **{f"{c}axis": dict(axis, title={"text": f"{c} (m)"})
                              for c in "xyz"}}
    else:
        layout["xaxis"] = dict(axis, title={"text": "x (m)"})
        layout["yaxis"] = dict(axis, title={"text": "y (m)"}, scaleanchor="x", scaleratio=1)
        layout["margin"] = {"l": 60, "r": 10, "t": 64, "b": 50}
    if n_states > 1:
        layout["updatemenus"] = [{
            "type": "buttons", "direction": "right", "showactive": True, "active": 0,
            "x": 0.01, "xanchor": "left", "y": 1.0, "yanchor": "top",
            "pad": {"t": 4, "l": 0}, "bgcolor": "white",
            "buttons": [{"label": label, "method": "skip", "args": [label]}
                        for label in ("solved", "start", "both")]}]
    return go.Figure(data=traces, layout=layout).to_plotly_json()


def _write_atomically(path, text):
    """`text` into `path` through a temporary file in its folder, renamed."""
    folder = os.path.dirname(os.path.abspath(path))
    try:
        handle, temporary = tempfile.mkstemp(prefix=".view-", suffix=".html", dir=folder)
    except OSError as error:
        raise OSError(error.errno, f"cannot write: {error.strerror}", os.fspath(path)) from None
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as f:
            f.write(text)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # as open() would make it
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def view(graph, solved=None, *, ground_truth=None, outliers=None, weights=None,
         color_by="kind", axes_every=0, max_edges=DEFAULT_MAX_EDGES, title=None,
         colors=None, output=None):
    """An interactive HTML page of `graph` (PoseGraph, PoseGraph2D or a g2o
    path), self-contained (plotly.js embedded), returned as a str; with
    `output`, also written there, atomically.

    solved        the solution: a SolveReport (its poses and, for a robust
                  solve, its edge weights and outliers), a graph with the
                  same vertex ids, or a g2o path
    ground_truth  a graph or g2o path with the true poses (matched by id),
                  drawn after the best rigid alignment to each state
    outliers      the edges a robust solve rejected: edge indices, a bool
                  mask (M,), or liegraph_solve's --summary_json (a path or
                  the parsed dict); default: the report's
    weights       GNC's weight per edge (M,), shown on hover; default: the
                  report's
    color_by      "kind" (odometry, loop closure, rejected) or "residual"
                  (log10 of each edge's g2o chi^2, one scale for both
                  states; rejected edges keep their colour)
    axes_every    draw the axes of every k-th pose (0: none)
    max_edges     loop closures drawn per state before they are thinned to
                  every k-th; also the poses on the ground truth's line, in
                  3-D on the odometry's line, and in 2-D the hover markers
                  per layer (rejected edges are always drawn whole)
    colors        overrides of COLORS (same keys)
    """
    if color_by not in ("kind", "residual"):
        raise ValueError(f"view: color_by must be 'kind' or 'residual' (got {color_by!r})")
    if int(axes_every) < 0:
        raise ValueError(f"view: axes_every must be >= 0 (got {axes_every})")
    if int(max_edges) < 1:
        raise ValueError(f"view: max_edges must be >= 1 (got {max_edges})")
    axes_every, max_edges = int(axes_every), int(max_edges)
    try:
        import plotly.offline
    except ImportError:
        raise ImportError("liegraph.view needs plotly (Debian: apt-get install "
                          "python3-plotly)") from None
    colors = dict(COLORS, **(colors or {}))
    input_path = graph
    graph = _as_graph(graph, "graph")
    name = _name(graph, input_path)
    if graph.num_vertices == 0:
        raise ValueError(f"{name}: no vertices to draw")
    report_weights = report_outliers = None
    solved_path = solved
    if solved is not None and hasattr(solved, "edge_weights"):  # a SolveReport
        if len(solved.edge_weights) == graph.num_edges:  # a robust solve
            report_weights = solved.edge_weights
            report_outliers = solved.outlier_edge_indices
        solved = solved.graph
    states = [("start", name, graph.poses)]
    if solved is not None:
        solved_graph = _as_graph(solved, "solved")
        solved_name = _name(solved_graph, solved_path)
        if (solved_graph.dimension != graph.dimension
                or solved_graph.num_vertices != graph.num_vertices):
            raise ValueError(f"{solved_name}: its vertices are not those of {name}")
        rows = _rows_by_id(graph, solved_graph, solved_name)
        states.append(("solved", solved_name, solved_graph.poses[rows]))
    truth = truth_poses = None
    if ground_truth is not None:
        truth_path = ground_truth
        truth = _as_graph(ground_truth, "ground_truth")
        if truth.dimension != graph.dimension:
            raise ValueError(f"{_name(truth, truth_path)}: a {truth.dimension}-D graph, "
                             f"not {graph.dimension}-D like {name}")
        truth_poses = truth.poses[_rows_by_id(graph, truth, _name(truth, truth_path))]
    if outliers is None:
        outliers = report_outliers
    outlier_mask = _outlier_mask(graph, outliers) if outliers is not None else None
    if weights is None:
        weights = report_weights
    if weights is not None:
        weights = np.asarray(weights, dtype=float)
        if weights.shape != (graph.num_edges,):
            raise ValueError(f"view: weights must have shape ({graph.num_edges},) "
                             f"(got {weights.shape})")

    kinds = _kinds(graph, outlier_mask)
    dimension = graph.dimension
    ends = graph.edge_indices
    of_kind = [np.flatnonzero(kinds == k) for k in range(3)]
    drawn = [of_kind[0], _every_kth(of_kind[1], max_edges), of_kind[2]]
    # 3-D: a long odometry is drawn through every k-th pose (WebGL lines
    # cost per point; SVG, in 2-D, simplifies a path by itself).
    odometry_rows, odometry_step = None, 1
    if dimension == 3 and len(of_kind[0]) > max_edges:
        odometry_rows, odometry_step = _thinned_line(ends, of_kind[0], max_edges)
    truth_rows = _every_kth(np.argsort(graph.ids, kind="stable"), max_edges)  # by id
    page_states, all_chi2 = [], []
    axes_rows = np.arange(0, graph.num_vertices, axes_every) if axes_every else None
    for label, state_name, poses in states:
        chi2 = edge_chi2(graph, poses)
        all_chi2.append(chi2)
        positions = _positions(graph, poses)
        summary, brief = _state_summary(label, state_name, graph, poses, chi2, truth,
                                        outlier_mask)
        state = {"label": label, "summary": summary, "brief": brief,
                 "positions": _typed(positions, np.float32),
                 "chi2": _typed(chi2, np.float32),
                 "chi2_total": float(chi2.sum())}
        if truth is not None:  # only the poses its line is drawn through
            aligned = _aligned(_positions(graph, truth_poses), positions)
            state["truth"] = _typed(aligned[truth_rows], np.float32)
        if axes_rows is not None:
            lengths = np.linalg.norm(positions[ends[:, 1]] - positions[ends[:, 0]], axis=1)
            typical = np.median(lengths[kinds == 0] if np.any(kinds == 0)
                                else lengths) if len(lengths) else 0.0
            length = 0.5 * typical if typical > 0 else 1.0
            state["axes"] = [_typed(tips, np.float32)
                             for tips in _axes_tips(graph, poses, axes_rows, length)]
        page_states.append(state)

    residual_range = (0.0, 1.0)
    if color_by == "residual" and graph.num_edges:
        logs = np.log10(np.maximum(np.concatenate(all_chi2), 1e-12))
        low, high = np.percentile(logs, [1, 99])
        low = max(low, high - 6)  # six decades: edges at ~0 would squash the rest
        residual_range = (float(low), float(max(high, low + 1e-6)))
    counts = [len(e) for e in of_kind]
    heading = title or (
        f"{_short(name)}: {graph.num_vertices} poses, {graph.num_edges} edges "
        f"({counts[1] + counts[2]} loop closures" +
        (f", {counts[2]} rejected" if outlier_mask is not None else "") + ")")
    ids = graph.ids
    fits_int32 = len(ids) == 0 or (ids.min() >= -2**31 and ids.max() < 2**31)
    payload = {
        "title": heading,
        "dimension": dimension,
        "color_by": color_by,
        "ids": _typed(ids, np.int32 if fits_int32 else np.float64),
        "edges": _typed(ends, np.int32),
        "lines": _lines(graph.edge_lines),
        "kinds": _typed(kinds, np.uint8),
        "weights": _typed(weights, np.float32) if weights is not None else None,
        "outliers_known": outlier_mask is not None,
        # None: all the edges of the kind.
        "drawn_edges": [None if len(d) == len(o) else _typed(d, np.int32)
                        for d, o in zip(drawn, of_kind)],
        "odometry_rows": None if odometry_rows is None else _typed(odometry_rows, np.int32),
        "odometry_note": f"odometry drawn through every {odometry_step}th pose",
        "marker_edges": None if dimension == 3 else [
            _typed(d if k == 2 else _every_kth(d, max_edges), np.int32)
            for k, d in enumerate(drawn)],
        "marker_poses": None if dimension == 3 else _typed(
            _every_kth(np.arange(graph.num_vertices), max_edges), np.int32),
        "axes_rows": _typed(axes_rows, np.int32) if axes_rows is not None else None,

        "states": page_states,
        "figure": _figure(dimension, len(page_states), counts,
                          [len(drawn[0]) // odometry_step, len(drawn[1]), len(drawn[2])],
                          colors, color_by, truth is not None, axes_every, residual_range),
    }
    text = _page(heading, payload, plotly.offline.get_plotlyjs())
    if output is not None:
        _write_atomically(output, text)
    return text


def _page(title, payload, plotly_js):
    import html

    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "_view.js"),
              encoding="utf-8") as f:
        script = f.read()
    # JSON inside <script> must not close it.
    data = json.dumps(payload, separators=(",", ":"), ensure_ascii=False).replace("</", "<\\/")
    return (
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        f"<title>{html.escape(title)}</title>\n"
        "<style>html, body { margin: 0; height: 100%; font-family: sans-serif; }\n"
        "#liegraph-view { width: 100%; height: 100vh; }</style>\n</head>\n<body>\n"
        "<div id=\"liegraph-view\"></div>\n"
        f"<script type=\"application/json\" id=\"liegraph-data\">{data}</script>\n"
        "<script>window.liegraphLoadedMs = performance.now();\n"  # the data are in
        "window.PlotlyConfig = {MathJaxConfig: 'local'};</script>\n"
        f"<script>{plotly_js}</script>\n"
        f"<script>{script}</script>\n"
        "</body>\n</html>\n")
