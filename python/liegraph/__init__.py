"""liegraph: pose-graph estimation on Lie groups, from Python.

The C++ library's Lie core (so3, se3, so2, se2, SE3), pose graphs as numpy
arrays (PoseGraph, PoseGraph2D), g2o/TUM files, generated graphs with ground
truth, solve() and the metrics. solve()'s keywords and values are the
command line's (liegraph_solve --help), its report's fields those of
--summary_json.

    import liegraph
    graph, truth = liegraph.generate(shape="sphere", seed=1)
    report = liegraph.solve(graph, parametrization="se3", ground_truth=truth)
    print(report.termination, report.final_cost, report.ate_rmse_m)
    liegraph.view(graph, report, ground_truth=truth, output="graph.html")

view() (liegraph/_view.py, needs plotly) writes the interactive page of a
graph: docs/view.md.
"""

import inspect as _inspect

from ._liegraph import (  # noqa: F401  (re-exported)
    SE3,
    InvalidArgumentError,
    InvalidInputError,
    IoError,
    NumericalFailureError,
    PoseGraph,
    PoseGraph2D,
    add_outliers,
    chordal_objective,
    format_g2o,
    g2o_chi2,
    generate,
    get_num_threads,
    parse_g2o,
    read_g2o,
    scale_information,
    se2,
    se3,
    set_num_threads,
    so2,
    so3,
    trajectory_errors,
    write_g2o,
    write_tum,
)
from . import _liegraph
from ._view import edge_chi2, edge_errors, view  # noqa: F401  (re-exported)
import sys as _sys

# The types are liegraph's (help(), repr and pickles name them so).
for _type in (SE3, PoseGraph, PoseGraph2D):
    _type.__module__ = __name__

# `import liegraph.so3` and `from liegraph.se3 import exp` work too.
for _name in ("so3", "se3", "so2", "se2"):
    _sys.modules[f"{__name__}.{_name}"] = getattr(_liegraph, _name)

__all__ = [
    "SE3", "PoseGraph", "PoseGraph2D", "SolveReport",
    "InvalidArgumentError", "InvalidInputError", "IoError",
    "NumericalFailureError", "add_outliers", "chordal_objective",
    "format_g2o", "g2o_chi2", "generate", "get_num_threads", "parse_g2o", "read_g2o", "scale_information", "se2",
    "se3", "set_num_threads", "so2", "so3", "solve", "solve_option_defaults",
    "trajectory_errors", "view", "edge_chi2", "edge_errors", "write_g2o", "write_tum",
]


class SolveReport:
    """What solve() found: the fields of liegraph_solve --summary_json, by
    the same names, as attributes (report.final_cost, report.termination,
    report.trace, ...) and in report.summary (a dict: the JSON's fields, at
    full precision, tables as arrays), plus what the JSON has no room for:

    poses, initial_poses   (N, 7) or (N, 3), like graph.poses (the JSON's
                           "poses", their number, is report.summary["poses"])

    Two fields are the tool's own: read_seconds is 0 (the graph was read
    before solve()), heap is "python" (the tool's --heap tuning is not
    applied in a Python process).
    edge_weights           GNC's final weight per edge (robust solves)
    outlier_edge_indices   the edges judged outliers, as indices
    message                Ceres' message
    graph                  the input graph with the solved poses
    solve_call_seconds     the wall time of the C++ Solve() call inside
                           solve() (the rest of solve() is the binding's)

    trace has one row per iteration of the last Ceres solve: iteration,
    cost, |gradient|_max, |step|, cumulative seconds, step accepted.
    """

    def __init__(self, fields, arrays, graph):
        self.summary = fields
        self.__dict__.update(arrays)
        self.graph = graph.with_poses(arrays["poses"])

    def __getattr__(self, name):
        summary = self.__dict__.get("summary", {})
        if name in summary:
            return summary[name]
        raise AttributeError(
            f"SolveReport has no field {name!r} (fields: "
            f"{', '.join(sorted(summary))})")

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.summary))

    def __repr__(self):
        s = self.summary
        return (f"SolveReport({s['termination']}, {s['iterations']} "
                f"iterations, final_cost={s['final_cost']!r})")


def _interrupted(message, report=None):
    """The KeyboardInterrupt solve() raises for Ctrl-C, carrying `report`
    (the current iterate, or None before the optimiser started)."""
    error = KeyboardInterrupt(message)
    error.report = report
    return error


def solve_option_defaults():
    """solve()'s keywords and their defaults (a dict, in order)."""
    return _liegraph._solve_option_defaults()


def solve(graph, *, ground_truth=None, **options):
    # The signature and docstring are set below from the C++ keyword table.
    try:
        fields, arrays = _liegraph._solve(graph, options, ground_truth)
    except KeyboardInterrupt as error:  # before the optimiser ran
        raise _interrupted(str(error)) from None
    ctrl_c = arrays.pop("ctrl_c")
    report = SolveReport(fields, arrays, graph)
    if fields["interrupted"] or ctrl_c:
        raise _interrupted(
            "interrupted: error.report has the solve's last iterate", report)
    return report


def _solve_signature():
    parameters = [
        _inspect.Parameter("graph", _inspect.Parameter.POSITIONAL_OR_KEYWORD),
        _inspect.Parameter("ground_truth", _inspect.Parameter.KEYWORD_ONLY,
                           default=None),
    ]
    for name, default in solve_option_defaults().items():
        parameters.append(_inspect.Parameter(
            name, _inspect.Parameter.KEYWORD_ONLY, default=default))
    return _inspect.Signature(parameters)


solve.__signature__ = _solve_signature()
solve.__doc__ = """Optimises the poses of `graph` (PoseGraph or PoseGraph2D) and returns a
SolveReport. Every keyword is a SolveOptions field, named and valued as
liegraph_solve's flag of the same name (--objective=g2o -> objective="g2o");
"auto" and None leave the choice to liegraph, as the tool does.

ground_truth   a graph (or g2o path) with the true poses: the report gains
               ate_rmse_m, rotation_rmse_deg, rpe_rmse_m (and, for robust
               solves, outlier_precision/outlier_recall)
on_iteration, on_phase, on_gnc_step, on_init_stage
               callables taking a dict, called during the solve (with the
               GIL); an exception raised in one stops the solve and is
               re-raised

The GIL is released while solving. Ctrl-C stops the solve at its next
check and raises KeyboardInterrupt, whose .report is the SolveReport at
the last iterate (termination INTERRUPTED; None when the optimiser had not
started); a second Ctrl-C before that check ends the process, as it ends
the tools. (Only where Python raises KeyboardInterrupt for Ctrl-C: on the
main thread, with Python's default SIGINT handler.) Bad options raise InvalidArgumentError (a
ValueError) or TypeError naming the keyword; graphs the solver cannot use
raise InvalidInputError with the tool's message. A solver failure is not an
exception: see report.usable and report.termination.

Defaults:
""" + "\n".join(f"    {k} = {v!r}" for k, v in solve_option_defaults().items())
