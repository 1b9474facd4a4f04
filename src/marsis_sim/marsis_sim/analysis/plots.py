"""``marsis plot BAG [BAG ...] [--out DIR] [--field /topic.path ...]``: PNG figures of runs.

The paper's figures (Figures 2-8: the applied pitch torque, then roll, yaw and pitch against
time), plus wheel speeds, boom tip deflections and the first modal coordinates. Several bags
overlay on shared axes with a legend (the bag's name). ``--field`` plots any recorded field
against time, as PlotJuggler does: ``/marsis/attitude.pitch_rad``,
``/marsis/wheels.speed_rad_s`` (every column of an array), ``/marsis/booms.tip_deflection_body_m.x``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..bag.dataset import Bag, open_bag
from ..bag.reader import BagError
from .style import boom_colour

LINESTYLES = ("-", "--", ":", "-.")

RPM = 60.0 / (2 * np.pi)


def _pyplot():
    from .style import pyplot
    return pyplot()


def split_field(bag: Bag, spec: str) -> tuple[str, str]:
    """``/topic/name.field.path`` -> (topic, field path), the topic being the longest recorded
    prefix."""
    best = max((t for t in bag.topics if spec.startswith(t + ".")), key=len, default=None)
    if best is None:
        raise BagError(f"--field {spec}: no recorded topic is a prefix of it "
                       f"(give /topic.field; topics: {', '.join(sorted(bag.topics))})")
    return best, spec[len(best) + 1:]


def _series(bag: Bag, topic: str, path: str):
    if topic not in bag or not len(bag[topic]):
        return None
    td = bag[topic]
    a = td[path]
    if a.dtype == object:
        raise BagError(f"{topic}.{path}: not a numeric field of fixed width (it cannot be plotted)")
    return td.t, np.asarray(a, dtype=float)


def _figure(plt, title, ylabel):
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.set_title(title)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    return fig, ax


def _save(fig, ax, out: Path, name: str, written: list) -> None:
    from .style import legend_below, save
    if ax.lines:
        legend_below(ax)
        f = out / name
        save(fig, f)
        written.append(f)
    else:
        import matplotlib.pyplot as plt
        plt.close(fig)


def plot_runs(bag_paths, out_dir: str | Path, fields=()) -> list[Path]:
    """Write the figures of ``bag_paths`` into ``out_dir``; returns the files written."""
    plt = _pyplot()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    bags = [(Path(p).name.removesuffix(".mcap") or str(p), open_bag(p)) for p in bag_paths]
    written: list[Path] = []
    standard = [
        ("fig2_pitch_torque.png", "Applied pitch disturbance torque (Figure 2)", "torque [N m]",
         "/marsis/disturbance", "torque_body_nm.z", 1.0),
        ("fig_roll.png", "Roll (about body X) vs LVLH", "roll [deg]", "/marsis/attitude", "roll_rad", np.rad2deg(1)),
        ("fig_yaw.png", "Yaw (about body Y, nadir) vs LVLH", "yaw [deg]", "/marsis/attitude", "yaw_rad", np.rad2deg(1)),
        ("fig_pitch.png", "Pitch (about body Z, orbit normal) vs LVLH", "pitch [deg]", "/marsis/attitude",
         "pitch_rad", np.rad2deg(1)),
    ]
    for fname, title, ylabel, topic, path, scale in standard:
        fig, ax = _figure(plt, title, ylabel)
        for label, bag in bags:
            s = _series(bag, topic, path)
            if s is not None:
                ax.plot(s[0], s[1] * scale, label=label, lw=1.2)
        _save(fig, ax, out, fname, written)
    # wheels: one line per wheel and bag
    fig, ax = _figure(plt, "Reaction-wheel speeds", "speed [rpm]")
    for label, bag in bags:
        s = _series(bag, "/marsis/wheels", "speed_rad_s")
        if s is not None:
            names = bag["/marsis/wheels"]["wheel_names"][0]
            for j in range(s[1].shape[1]):
                ax.plot(s[0], s[1][:, j] * RPM, label=f"{label}: {names[j]}", lw=1.0)
    _save(fig, ax, out, "wheels.png", written)
    fig, ax = _figure(plt, "Boom tip deflection (elastic; each boom's largest body-axis component)",
                      "deflection [m]")
    for i, (label, bag) in enumerate(bags):         # each boom its colour, each bag its line style
        if "/marsis/booms" in bag and len(bag["/marsis/booms"]):
            b = bag["/marsis/booms"]
            if b["tip_deflection_body_m.x"].ndim == 2 and b["tip_deflection_body_m.x"].shape[1]:
                tips = b.vector("tip_deflection_body_m")            # n x booms x 3
                for j, name in enumerate(b["boom_names"][0]):
                    k = int(np.argmax(np.abs(tips[:, j]).max(axis=0)))
                    ax.plot(b.t, tips[:, j, k], label=f"{label}: {name} ({'xyz'[k]})", lw=1.0,
                            color=boom_colour(name), ls=LINESTYLES[i % len(LINESTYLES)])
    _save(fig, ax, out, "booms.png", written)
    fig, ax = _figure(plt, "Modal coordinates (first six)", "eta [sqrt(kg) m]")
    for label, bag in bags:
        s = _series(bag, "/marsis/booms", "modal_coordinates")
        if s is not None and s[1].ndim == 2:
            for j in range(min(6, s[1].shape[1])):
                ax.plot(s[0], s[1][:, j], label=f"{label}: mode {j + 1}", lw=0.9)
    _save(fig, ax, out, "modal.png", written)
    for spec in fields:
        fig, ax = _figure(plt, spec, spec.rsplit(".", 1)[-1])
        for label, bag in bags:
            topic, path = split_field(bag, spec)
            s = _series(bag, topic, path)
            if s is None:
                continue
            y = s[1] if s[1].ndim == 2 else s[1][:, None]
            for j in range(y.shape[1]):
                ax.plot(s[0], y[:, j], label=label + (f" [{j}]" if y.shape[1] > 1 else ""), lw=1.0)
        _save(fig, ax, out, "field_" + spec.strip("/").replace("/", "_").replace(".", "_") + ".png", written)
    return written


def cmd_plot(a) -> int:
    files = plot_runs(a.bags, a.out, a.field or ())
    print(f"wrote {len(files)} figures to {a.out}: " + ", ".join(f.name for f in files))
    return 0
