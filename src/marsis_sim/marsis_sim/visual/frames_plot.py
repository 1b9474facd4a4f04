"""One animation frame: the deformed vehicle in 3D (LVLH axes) beside the pitch angle and the
tip deflections, with a cursor at the frame's time. The figure is drawn once; each frame
restores that background and draws only what moves (blitting: a full draw of the 3D axes
costs some 0.2 s here, the moving artists a few milliseconds)."""
from __future__ import annotations

import numpy as np

from ..analysis.style import boom_colour, legend_below, pyplot
from ..physics.frames import dcm
from ..physics.vehicle.shapes import BOX_EDGES, axis_basis, bus_box_corners

AXES = "XYZ"


def _disc(center, radius, axis, n: int = 24) -> np.ndarray:
    x, y, _z = axis_basis(axis).T
    a = np.linspace(0, 2 * np.pi, n + 1)
    return np.asarray(center) + radius * (np.outer(np.cos(a), x) + np.outer(np.sin(a), y))


class FramePlot:
    def __init__(self, track, model, scale: float, speed: float, dpi: int = 80):
        plt = pyplot()
        self.plt, self.track, self.model = plt, track, model
        self.scale, self.speed = scale, speed
        self.fig = plt.figure(figsize=(11.0, 5.6), dpi=dpi)
        gs = self.fig.add_gridspec(2, 2, width_ratios=(1.3, 1.0), hspace=0.6, wspace=0.22,
                                   left=0.0, right=0.97, top=0.9, bottom=0.2)
        self.ax3 = self.fig.add_subplot(gs[:, 0], projection="3d")
        self.ax_p = self.fig.add_subplot(gs[0, 1])
        self.ax_t = self.fig.add_subplot(gs[1, 1])
        self._scene_axes()
        t = track.t_s
        pitch_deg = np.rad2deg(track.pitch_rad)
        self.ax_p.plot(t, pitch_deg, color="C0", label="pitch")
        self.ax_p.set(xlabel="time [s]", ylabel="pitch [deg]", title="pitch angle (LVLH to body)")
        self.dot_p, = self.ax_p.plot([t[0]], [pitch_deg[0]], "o", color="C3", ms=5)
        tip = track.tip_deflection_body_m
        self.tip_axis = [int(np.argmax(np.sqrt(np.mean(tip[:, j] ** 2, axis=0)))) for j in range(tip.shape[1])]
        self.tip = np.column_stack([tip[:, j, a] for j, a in enumerate(self.tip_axis)]) if tip.size else np.zeros((t.size, 0))
        for j, name in enumerate(track.boom_names):
            self.ax_t.plot(t, self.tip[:, j], color=boom_colour(name), label=f"{name} ({AXES[self.tip_axis[j]]})")
        self.ax_t.set(xlabel="time [s]", ylabel="tip deflection [m]", title="boom tip deflection (body axes)")
        legend_below(self.ax_t, below=0.32)
        self.dots_t = [self.ax_t.plot([t[0]], [self.tip[0, j]], "o", color=boom_colour(name), ms=4)[0]
                       for j, name in enumerate(track.boom_names)]
        self.cursors = [ax.axvline(t[0], color="0.3", lw=0.8, ls="--") for ax in (self.ax_p, self.ax_t)]
        self.title = self.fig.suptitle("")
        self.moving = ([a for _, _, a in self.solid_lines] + self.undeformed + self.boom_lines + self.hinges +
                       [self.dot_p] + self.dots_t + self.cursors + [self.title])
        for a in self.moving:
            a.set_animated(True)            # left out of the full draw: the background
        self.fig.canvas.draw()
        self.background = self.fig.canvas.copy_from_bbox(self.fig.bbox)
        w, h = self.fig.canvas.get_width_height()
        self.size = (w, h)

    def _scene_axes(self) -> None:
        ax, m = self.ax3, self.model
        self.solid_lines = []
        for s in m.solids:
            if s.shape == "disc":
                self.solid_lines.append((_disc(s.center_body_m, s.radius_m, s.axis_body), None,
                                         ax.plot([], [], [], color="0.55", lw=0.8)[0]))
            else:
                c = bus_box_corners([max(v, 0.01) for v in s.size_m], s.center_body_m)
                color = "goldenrod" if min(s.size_m) > 0.1 else "navy"
                edges = np.array([[c[a], c[b], np.full(3, np.nan)] for a, b in BOX_EDGES]).reshape(-1, 3)
                self.solid_lines.append((edges, None, ax.plot([], [], [], color=color, lw=0.8)[0]))
        self.undeformed = [ax.plot(*b.undeformed_body_m.T, color="0.75", lw=0.8, ls=":")[0] for b in m.nodes]
        self.boom_lines = [ax.plot([], [], [], color=boom_colour(b.name), lw=2.0, label=b.name)[0]
                           for b in m.nodes]
        self.hinges = [ax.plot([], [], [], ".", color="0.2", ms=3)[0] for _ in m.nodes]
        span = max(float(np.max(np.abs(b.undeformed_body_m))) for b in m.nodes) if m.nodes else 5.0
        ax.set(xlim=(-span, span), ylim=(-0.5 * span, 0.5 * span), zlim=(-0.3 * span, 0.3 * span),
               xlabel="LVLH x [m]", ylabel="LVLH y [m]", zlabel="LVLH z [m]")
        ax.set_box_aspect((2.0, 1.0, 0.6), zoom=1.15)
        ax.view_init(elev=52, azim=-70)
        ax.set_yticks(np.arange(-10, 11, 5))
        ax.set_zticks(np.arange(-5, 6, 5))
        for a in (ax.xaxis, ax.yaxis, ax.zaxis):
            a.set_pane_color((1.0, 1.0, 1.0, 0.0))
        ax.set_title(f"deformed vehicle (booms' deflection x{self.scale:g}; dotted: undeformed)", fontsize=9)
        ax.legend(loc="lower center", ncol=3, fontsize=7, frameon=False, bbox_to_anchor=(0.5, -0.08))

    def render(self, i: int) -> np.ndarray:
        """The RGBA image of sample ``i``."""
        tr, m = self.track, self.model
        R = dcm(tr.q_lvlh_to_body[i])              # body coordinates to LVLH ones
        for pts, _, art in self.solid_lines:
            p = pts @ R.T
            art.set_data_3d(p[:, 0], p[:, 1], p[:, 2])
        for b, line, dots, und, n in zip(m.booms(tr.modal_coordinates[i]), self.boom_lines, self.hinges,
                                         self.undeformed, m.nodes):
            u = n.undeformed_body_m @ R.T
            und.set_data_3d(u[:, 0], u[:, 1], u[:, 2])
            p = b.nodes_body_m @ R.T
            line.set_data_3d(p[:, 0], p[:, 1], p[:, 2])
            h = p[b.hinge]
            dots.set_data_3d(h[:, 0], h[:, 1], h[:, 2])
        t = tr.t_s[i]
        self.dot_p.set_data([t], [np.rad2deg(tr.pitch_rad[i])])
        for j, d in enumerate(self.dots_t):
            d.set_data([t], [self.tip[i, j]])
        for c in self.cursors:
            c.set_xdata([t, t])
        self.title.set_text(f"t = {t:6.1f} s of {tr.t_s[-1]:.0f} s   ({self.speed:g}x real time)")
        c = self.fig.canvas
        c.restore_region(self.background)
        for a in self.moving:
            a.axes.draw_artist(a) if a.axes is not None else self.fig.draw_artist(a)
        return np.asarray(c.buffer_rgba()).copy()

    def close(self) -> None:
        self.plt.close(self.fig)
