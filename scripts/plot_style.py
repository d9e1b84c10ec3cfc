"""One look for every liegraph plot (benchmark report, robust benchmark,
plot-graph.py): resolution, page size, fonts, and what each colour and line
style means. Import it before pyplot is used and call apply().

A colour always names the same thing: a parametrization in the
parametrization plots, a robust method in the robust plots, a kind of edge in
the graph plots. A line style always names the start: solid = the file's
poses, dashed = the chordal initialisation, dotted = odometry.
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 150
PAGE_WIDTH = 7.0  # inches: a printed page's text width
FONT_PT = 9  # the smallest text anywhere (ticks and legends included)

PARAMETRIZATION_COLORS = {
    "se3": "tab:blue",
    "se3_left": "tab:orange",
    "so3xr3": "tab:green",
    "quaternion": "tab:red",
    "quaternion/autodiff": "black",  # the Ceres-example configuration
}
INIT_STYLES = {"file": "-", "chordal": "--", "odometry": ":"}
METHOD_STYLES = {  # colour, marker
    "none": ("tab:gray", "o"),
    "huber": ("tab:olive", "s"),
    "cauchy": ("tab:purple", "^"),
    "gnc_tls": ("tab:blue", "D"),
    "gnc_gm": ("tab:orange", "v"),
    "gnc_tls_joint": ("tab:cyan", "P"),
    "gnc_gm_joint": ("tab:brown", "X"),
    "gnc_tls_tree": ("tab:green", "*"),
    "gnc_gm_tree": ("tab:red", "h"),
    "gnc_tls_chordal": ("tab:pink", "p"),
    "gnc_gm_chordal": ("tab:olive", "d"),
    "gnc_tls_information": ("black", "x"),
}
EDGE_COLORS = {
    "trajectory": "tab:blue",
    "loop closure": "tab:gray",
    "outlier": "tab:red",
    "ground truth": "black",
}


def apply():
    plt.rcParams.update({
        "figure.dpi": DPI,
        "savefig.dpi": DPI,
        "font.size": FONT_PT,
        "axes.titlesize": FONT_PT + 1,
        "axes.labelsize": FONT_PT,
        "xtick.labelsize": FONT_PT,
        "ytick.labelsize": FONT_PT,
        "legend.fontsize": FONT_PT,
        "figure.titlesize": FONT_PT + 2,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "lines.linewidth": 1.3,
    })


def figure(rows=1, columns=1, height_per_row=3.0, width=PAGE_WIDTH, **kwargs):
    """A page-wide figure of rows x columns axes."""
    return plt.subplots(rows, columns, figsize=(width, height_per_row * rows), **kwargs)


def save(fig, path, tight=True):
    if tight:
        fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def legend_below(fig, handles, labels, columns):
    """Lays the figure out with a legend under its axes: the figure grows by
    the legend's height, so the axes keep their size."""
    rows = -(-len(labels) // columns)
    legend_inches = 0.05 + rows * FONT_PT * 1.7 / 72
    width, height = fig.get_size_inches()
    fig.set_size_inches(width, height + legend_inches)
    fig.legend(handles, labels, loc="lower center", ncol=columns, frameon=False)
    fig.tight_layout(rect=(0, legend_inches / (height + legend_inches), 1, 1))
