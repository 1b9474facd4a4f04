"""``marsis modes --plot DIR [--mode K ...]``: the vehicle's free-free modes and the booms' own
modes as figures (no ROS).

A vehicle mode is drawn undeformed (grey) and deformed (colour): the bus box and every boom
along its span through its nodes, the fold hinges marked, the bus's own translation and rotation
included, the deflection scaled so that the largest displacement is a stated fraction of the
dipole's span; in 3D and in the two body planes the mode moves most. Each is titled with its
frequency, its label (what moves) and the boom mode that dominates it with that mode's
effective mass. A boom mode (Table 2) is its deflection along the span in the boom's two
transverse directions, titled with its frequency beside the paper's.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..params import ParameterError
from ..physics.vehicle.shapes import BOX_EDGES, boom_nodes, bus_box_corners
from .style import pyplot, save

N_FLEXIBLE = 12
from .style import BOOM_COLOURS as COLOURS


def _dominant_boom_mode(v, eta: np.ndarray) -> str:
    j = int(np.argmax(np.abs(eta)))
    for b in v.blocks:
        if b.index.start <= j < b.index.stop:
            i = j - b.index.start
            em = b.modes.effective_mass[i, :3]
            ax = int(np.argmax(em))
            return (f"{b.mount.name} mode {i + 1} ({b.modes.frequencies_hz[i]:.4g} Hz), effective mass "
                    f"{em[ax]:.3g} kg along boom {'xyz'[ax]}")
    return "-"


def bus_box(v) -> tuple:
    """The bus box (size, centre in the body frame) as the mass budget draws it: its platform."""
    from ..physics.vehicle.mass_budget import load_budget
    from ..visual.scene import solids
    box = max((s for s in solids(load_budget(), v.com_bus_m) if s.shape == "box"), key=lambda s: np.prod(s.size_m))
    return box.size_m, box.center_body_m


def vehicle_mode_geometry(v, x: np.ndarray, scale: float):
    """Undeformed and deformed bus corners and boom nodes of a free-free eigenvector ``x``."""
    from ..physics.vehicle.shapes import deflections_body_m
    N = v.params.wheels.count
    u, th, eta = x[0:3], x[3:6], x[6 + N:]
    nodes = boom_nodes(v)
    corners0 = bus_box_corners(*bus_box(v))
    move = lambda p: u + np.cross(th, p)                             # noqa: E731  the bus's rigid motion
    corners = corners0 + scale * np.array([move(c) for c in corners0])
    booms0 = [bn.undeformed_body_m for bn in nodes]
    booms = [b0 + scale * (np.array([move(p) for p in b0]) + d)
             for b0, d in zip(booms0, deflections_body_m(nodes, eta))]
    return nodes, corners0, corners, booms0, booms


def _scale_for(v, x: np.ndarray, target_m: float) -> float:
    nodes, c0, c1, b0, b1 = vehicle_mode_geometry(v, x, 1.0)
    disp = max(np.abs(c1 - c0).max(), max(np.abs(b - a).max() for a, b in zip(b0, b1)))
    return target_m / disp if disp > 0 else 1.0


def _draw(ax, pts_corners, booms, nodes, plane=None, style="-", colour=None, alpha=1.0, label=True):
    idx = {"XY": (0, 1), "XZ": (0, 2), "YZ": (1, 2)}.get(plane)
    for a, b in BOX_EDGES:
        seg = pts_corners[[a, b]]
        if idx is None:
            ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], style, color=colour or "0.3", alpha=alpha, lw=0.8)
        else:
            ax.plot(seg[:, idx[0]], seg[:, idx[1]], style, color=colour or "0.3", alpha=alpha, lw=0.8)
    for bn, p in zip(nodes, booms):
        c = colour or COLOURS.get(bn.name, "k")
        lab = bn.name if label and colour is None else None
        if idx is None:
            ax.plot(p[:, 0], p[:, 1], p[:, 2], style, color=c, alpha=alpha, lw=1.4, label=lab)
            h = p[bn.hinge]
            ax.plot(h[:, 0], h[:, 1], h[:, 2], "o", color=c, alpha=alpha, ms=2.5)
        else:
            ax.plot(p[:, idx[0]], p[:, idx[1]], style, color=c, alpha=alpha, lw=1.4, label=lab)
            h = p[bn.hinge]
            ax.plot(h[:, idx[0]], h[:, idx[1]], "o", color=c, alpha=alpha, ms=2.5)


def _planes(nodes, b0, b1) -> tuple[str, str]:
    """The two body planes that matter: X-Y (every boom lies in it) and, beside it, X-Z when
    the dipoles (along X) move more than the monopole, else Y-Z (the monopole's other plane)."""
    move = {bn.name: np.abs(b - a).max() for bn, a, b in zip(nodes, b0, b1)}
    dip = max((m for n, m in move.items() if n.startswith("dipole")), default=0.0)
    return ("XY", "XZ") if dip >= move.get("monopole", 0.0) else ("XY", "YZ")


def plot_vehicle_modes(v, out: Path, modes: list[int] | None = None, target_fraction: float = 0.12) -> list[Path]:
    """Figures of vehicle modes ``modes`` (1-based as Table 2 counts them; default: the first
    :data:`N_FLEXIBLE` flexible ones) into ``out``."""
    from ..physics.vehicle.modes import classify_mode, free_free_eigen
    n_zero = 6 + v.params.wheels.count
    modes = modes or list(range(n_zero + 1, n_zero + N_FLEXIBLE + 1))
    f, X = free_free_eigen(v, max(modes))
    bad = [k for k in modes if not n_zero < k <= f.size]
    if bad:
        raise ParameterError(f"--mode {bad[0]}: allowed {n_zero + 1}..{f.size} (modes 1-{n_zero} are the rigid-body "
                             f"and wheel modes; the vehicle has {f.size} modes with {v.params.modes_per_boom} per boom)")
    plt = pyplot()
    written = []
    span = 20.0
    for k in modes:
        x = X[:, k - 1]
        s = _scale_for(v, x, target_fraction * span)
        nodes, c0, c1, b0, b1 = vehicle_mode_geometry(v, x, s)
        label = classify_mode(v, f[k - 1], x).label()
        fig = plt.figure(figsize=(14, 4.8))
        ax3 = fig.add_subplot(1, 3, 1, projection="3d")
        _draw(ax3, c0, b0, nodes, style="--", colour="0.65", alpha=0.8)
        _draw(ax3, c1, b1, nodes)
        ax3.set_xlabel("X, roll [m]", labelpad=6)
        ax3.set_ylabel("Y, yaw (nadir) [m]", labelpad=6)
        ax3.set_zlabel("Z, pitch [m]", labelpad=6)
        ax3.set(xlim=(-21, 21), ylim=(-10, 10), zlim=(-10, 10))     # one scale on every axis
        ax3.set_box_aspect((2.1, 1.0, 1.0))
        ax3.set_title("3D (body axes)")
        for i, plane in enumerate(_planes(nodes, b0, b1)):
            ax = fig.add_subplot(1, 3, 2 + i)
            _draw(ax, c0, b0, nodes, plane, "--", "0.65", 0.8, label=False)
            _draw(ax, c1, b1, nodes, plane, label=False)
            ax.set_xlabel(f"{plane[0]} [m]")
            ax.set_ylabel(f"{plane[1]} [m]")
            ax.set_title(f"{plane} plane")
            ax.set_aspect("equal", adjustable="datalim")
        fig.suptitle(f"Vehicle mode {k}: {f[k - 1]:.5g} Hz, {label}\n"
                     f"dominant: {_dominant_boom_mode(v, x[6 + v.params.wheels.count:])}; deflection scaled x{s:.3g} "
                     f"(largest = {100 * target_fraction:g} % of the dipole's span), grey: undeformed, dots: hinges",
                     fontsize=10, y=1.06)
        h, lab = ax3.get_legend_handles_labels()
        fig.legend(h, lab, loc="lower center", bbox_to_anchor=(0.5, -0.06), ncol=3, frameon=False)
        fig.subplots_adjust(wspace=0.6)
        p = Path(out) / f"vehicle_mode_{k:02d}.png"
        save(fig, p)
        written.append(p)
    return written


def plot_boom_modes(v, out: Path, table2: dict, n: int = 6) -> list[Path]:
    """Each boom model's first ``n`` modes along its span, beside Table 2's frequency."""
    plt = pyplot()
    written = []
    for model in ("dipole", "monopole"):
        md = v.boom_modes[model]
        x = md.node_x_m
        nn = x.size
        fig, axes = plt.subplots(2, (n + 1) // 2, figsize=(13, 6.4), sharex=True)
        fig.subplots_adjust(wspace=0.3, hspace=0.35)
        for j, ax in enumerate(axes.ravel()[:n]):
            uy, uz = md.shapes[np.arange(nn) * 6 + 1, j], md.shapes[np.arange(nn) * 6 + 2, j]
            ax.plot(x, uy, label="along boom y", color="#1f77b4")
            ax.plot(x, uz, label="along boom z", color="#ff7f0e")
            hinge = np.zeros(nn, dtype=bool)
            hinge[:-1] = np.diff(x) <= 1e-12
            ax.plot(x[hinge], uy[hinge], "o", ms=2, color="#1f77b4")
            ax.plot(x[hinge], uz[hinge], "o", ms=2, color="#ff7f0e")
            em = md.effective_mass[j, :3]
            paper = table2[model][j] if j < len(table2[model]) else float("nan")
            ax.set_title(f"mode {j + 1}: {md.frequencies_hz[j]:.4g} Hz (Table 2: {paper:.4g})\n"
                         f"{md.kind[j]}, effective mass {em.max():.3g} kg", fontsize=9)
            ax.set_ylabel("shape [1/sqrt(kg)]")
        for ax in axes[-1]:
            ax.set_xlabel("span from the root [m]")
        fig.suptitle(f"The {model} boom's own modes (on its root springs, the bus held); dots: the fold hinges",
                     fontsize=11)
        h, lab = axes.ravel()[0].get_legend_handles_labels()
        fig.legend(h, lab, loc="lower center", bbox_to_anchor=(0.5, -0.03), ncol=2, frameon=False)
        p = Path(out) / f"boom_modes_{model}.png"
        save(fig, p)
        written.append(p)
    return written


def plot_modes(out: str | Path, modes: list[int] | None = None) -> list[Path]:
    from ..physics.structure.report import reference
    from ..physics.vehicle.model import load_vehicle
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".marsis_write_test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise ParameterError(f"--plot {out}: cannot write there ({exc.strerror})") from None
    v = load_vehicle()
    return plot_vehicle_modes(v, out, modes) + plot_boom_modes(v, out, reference()["table2_frequencies_hz"])
