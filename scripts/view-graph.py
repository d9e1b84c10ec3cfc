#!/usr/bin/python3
"""Writes one self-contained HTML page to explore a pose graph in a browser
(offline: plotly.js is embedded): the trajectory before and (given SOLVED)
after a solve, in 3-D (2-D for a planar graph), with buttons for the start,
the solution or both; odometry, loop closures, the edges a robust solve
rejected (--outliers=SUMMARY.json) and the aligned ground truth as layers
the legend toggles. Hovering a line (3-D) or a marker (2-D) shows a pose's
id and position and each edge there: its ids, file line, g2o chi^2 (the
squared whitened residual), share of the total, and inlier flag.

  scripts/view-graph.py IN.g2o [SOLVED.g2o] [--ground_truth=T.g2o]
                        [--outliers=SUMMARY.json] [--color=kind|residual]
                        [--axes_every=K] [--max_edges=N] -o OUT.html

This is liegraph.view() (python/liegraph/_view.py) on the command line.
Every file is read by liegraph's reader (the Python module's read_g2o), so
a bad file gets the reader's "file:line: what is wrong" and exit status 2.
OUT.html is written atomically. Needs Debian's /usr/bin/python3 with
python3-plotly, python3-numpy and python3-matplotlib (for plot_style's
colours), and the liegraph module built (build/python, or installed);
docs/view.md has more.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_style import EDGE_COLORS  # noqa: E402
from matplotlib.colors import to_hex  # noqa: E402


class InputError(Exception):
    """A message for the user; the script exits with status 2."""


def import_liegraph(given):
    """The liegraph module: from --module_dir or $LIEGRAPH_PYTHONPATH if
    given, else wherever Python finds it, else the build tree's
    build/python."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    folder = given or os.environ.get("LIEGRAPH_PYTHONPATH")
    if folder:
        sys.path.insert(0, folder)
    try:
        import liegraph
    except ImportError:
        if folder:
            raise InputError(f"no liegraph Python module in {folder}")
        sys.path.insert(0, os.path.join(root, "build", "python"))
        try:
            import liegraph
        except ImportError as error:
            raise InputError(f"the liegraph Python module is not built ({error}): build it "
                             "(scripts/build.sh), or pass --module_dir=BUILD/python")
    if not hasattr(liegraph, "view"):
        raise InputError(f"{os.path.dirname(liegraph.__file__)}: a liegraph module without "
                         "view(): rebuild it")
    return liegraph


def at_least(minimum):
    """An argparse type: an integer >= minimum."""
    def parse(text):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer")
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{text} is less than {minimum}")
        return value
    return parse


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("input", metavar="IN.g2o", help="the graph (its poses are the start)")
    parser.add_argument("solved", metavar="SOLVED.g2o", nargs="?",
                        help="the same graph solved (liegraph_solve --output)")
    parser.add_argument("--ground_truth", help="g2o file with the true poses (matched by id)")
    parser.add_argument("--outliers", help="--summary_json of a robust solve: its outlier_edges "
                        "are drawn as rejected, in red")
    parser.add_argument("--color", choices=("kind", "residual"), default="kind",
                        help="colour edges by kind (default) or by log10 of their g2o chi^2")
    parser.add_argument("--axes_every", type=at_least(0), default=0, metavar="K",
                        help="draw the axes of every K-th pose (default 0: none)")
    parser.add_argument("--max_edges", type=at_least(1), default=20_000, metavar="N",
                        help="loop closures (and, in 3-D, odometry poses) drawn per state before "
                        "they are thinned to every k-th; rejected edges never are (default "
                        "20000; docs/view.md has the times)")
    parser.add_argument("--title", help="the page's heading (default: the file and its counts)")
    parser.add_argument("--module_dir", help="folder holding the liegraph package (default: "
                        "$LIEGRAPH_PYTHONPATH, then Python's path, then the build tree's "
                        "build/python)")
    parser.add_argument("-o", "--output", required=True, metavar="OUT.html")
    args = parser.parse_args()
    try:
        liegraph = import_liegraph(args.module_dir)
        liegraph.view(args.input, args.solved, ground_truth=args.ground_truth,
                      outliers=args.outliers, color_by=args.color, axes_every=args.axes_every,
                      max_edges=args.max_edges, title=args.title,
                      colors={kind: to_hex(color) for kind, color in EDGE_COLORS.items()},
                      output=args.output)
    except (InputError, ValueError, ImportError) as error:  # the reader's file:line among them
        print(f"view-graph.py: {error}", file=sys.stderr)
        sys.exit(2)
    except OSError as error:
        text = f"{error.filename or args.output}: {error.strerror}" if error.strerror else error
        print(f"view-graph.py: {text}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
