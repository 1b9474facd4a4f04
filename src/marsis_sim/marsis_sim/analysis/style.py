"""The one figure style of every figure the workspace draws (``marsis plot``, ``report``,
``modes --plot``, ``animate``, the campaign report): matplotlib without a display, one font size
scheme, grids, and legends outside the data (below the axes) so that they never cover a curve."""
from __future__ import annotations

STYLE = {
    "figure.dpi": 110, "savefig.dpi": 110, "font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10,
    "legend.fontsize": 8, "xtick.labelsize": 9, "ytick.labelsize": 9, "axes.grid": True, "grid.alpha": 0.3,
    "lines.linewidth": 1.2, "figure.autolayout": False,
}


#: each boom's colour in every figure and the 3D scene (plot, animate, modes, /marsis/scene)
BOOM_COLOURS = {"dipole_minus_x": "#1f77b4", "dipole_plus_x": "#2ca02c", "monopole": "#d62728"}
OTHER_BOOM = "#7f7f7f"


def boom_colour(name: str) -> str:
    return BOOM_COLOURS.get(name, OTHER_BOOM)


def rgba(hex_colour: str, alpha: float = 1.0) -> tuple[float, float, float, float]:
    """``#rrggbb`` as four floats in [0, 1] (a ROS ColorRGBA's)."""
    h = hex_colour.lstrip("#")
    return tuple(int(h[i:i + 2], 16) / 255.0 for i in (0, 2, 4)) + (float(alpha),)


def pyplot():
    """matplotlib's pyplot on the Agg backend, with :data:`STYLE`."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update(STYLE)
    return plt


def legend_below(ax, ncol: int | None = None, below: float = 0.16) -> None:
    """The legend under the axes (``below``: its top, as a fraction of the axes' height under
    them, clear of the x label), in as many columns as fit, never over the data."""
    handles, labels = ax.get_legend_handles_labels()
    if not handles:
        return
    n = ncol or min(len(labels), 3)
    ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -below), ncol=n, frameon=False)


def save(fig, path) -> None:
    """Save with room for an outside legend."""
    fig.savefig(path, bbox_inches="tight")
    import matplotlib.pyplot as plt
    plt.close(fig)
