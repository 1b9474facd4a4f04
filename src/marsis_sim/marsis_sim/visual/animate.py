"""Animations of a run: the deformed vehicle in 3D beside the pitch angle and the booms' tip
deflections against time, a cursor moving along them (matplotlib frames; GIF with Pillow, MP4
with ffmpeg where it is on the PATH).

    >>> from marsis_sim.visual.animate import animate_bag
    >>> animate_bag("bags/paper_closed_loop_flex_2pct", "run.gif", speed=10)

    >>> from marsis_sim.visual.animate import Track, animate     # an in-process trajectory
    >>> animate(Track.from_trajectory(tr, boom_names), SceneModel(plant_params), "run.gif")
"""
from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..params import ParameterError

FORMATS = (".gif", ".mp4")


@dataclass
class Track:
    """A run's samples as an animation needs them (SI units; one row per sample)."""

    t_s: np.ndarray                     # n, from the run's start
    q_lvlh_to_body: np.ndarray          # n x 4, scalar last
    pitch_rad: np.ndarray               # n
    modal_coordinates: np.ndarray       # n x modes [sqrt(kg) m]
    tip_deflection_body_m: np.ndarray   # n x booms x 3
    boom_names: tuple
    t0_s: float = 0.0                   # the plant's time of the first sample (the orbit's clock)

    @classmethod
    def from_trajectory(cls, tr, boom_names, t0_s: float = 0.0) -> "Track":
        """From an in-process :class:`~marsis_sim.simulate.Trajectory`."""
        from ..physics.frames import from_euler_zxy
        e = np.asarray(tr.euler_rad, dtype=float)
        q = np.array([from_euler_zxy(*row) for row in e])
        return cls(np.asarray(tr.t_s, dtype=float) - float(tr.t_s[0]), q, e[:, 1], np.asarray(tr.modal_coordinates),
                   np.asarray(tr.tip_deflection_body_m), tuple(boom_names), t0_s + float(tr.t_s[0]))

    def __post_init__(self):
        if self.t_s.size < 2:
            raise ParameterError(f"the run has {self.t_s.size} sample(s): an animation needs two or more")


def track_from_bag(bag_dir) -> tuple[Track, dict]:
    """The track of a recorded run and the plant's parameters it ran with (the bag's
    ``launch/plant.params.yaml``). One-line errors for what cannot be animated."""
    import yaml
    from ..bag.dataset import open_bag
    from ..bag.reader import BagError
    from ..scenario.derived import PLANT_PARAMS_FILE
    bag = open_bag(bag_dir)
    d = Path(bag.path)
    d = d if d.is_dir() else d.parent
    pf = d / "launch" / PLANT_PARAMS_FILE
    try:
        params = yaml.safe_load(pf.read_text())
    except OSError:
        raise ParameterError(f"{bag_dir}: no {pf.relative_to(d)} beside the bag (the launcher writes it): "
                             f"the vehicle of the run cannot be rebuilt") from None
    if (params.get("plant") or {}).get("model", "flexible") == "rigid":
        raise ParameterError(f"{bag_dir}: a rigid run (plant.model: rigid): it has no booms to animate")
    att_topic = (bag.run or {}).get("progress_topic") or "/marsis/attitude"   # the truth, with faults
    for topic in (att_topic, "/marsis/booms"):
        if topic not in bag or len(bag[topic]) == 0:
            what = "boom state" if topic == "/marsis/booms" else "attitude"
            raise ParameterError(f"{bag_dir}: no {what} in the bag ({topic}): nothing to animate")
    att, booms = bag[att_topic], bag["/marsis/booms"]
    common, ia, ib = np.intersect1d(att.step, booms.step, return_indices=True)
    if common.size < 2:
        raise ParameterError(f"{bag_dir}: {common.size} step(s) with both attitude and boom state: an animation needs two or more")
    q = np.column_stack([att[f"q_lvlh_to_body.{c}"][ia] for c in "xyzw"])
    try:
        eta = np.asarray(booms["modal_coordinates"])[ib]
        tip = np.stack([np.column_stack([booms[f"tip_deflection_body_m.{c}"][ib, j] for c in "xyz"])
                        for j in range(booms["tip_deflection_body_m.x"].shape[1])], axis=1)
        names = tuple(booms["boom_names"][0])
    except (BagError, IndexError) as exc:
        raise ParameterError(f"{bag_dir}: the boom state cannot be read ({exc})") from None
    t = att.t[ia]
    t0 = float((params.get("plant") or {}).get("t_start_s", 0.0))
    return Track(t - t[0], q, att["pitch_rad"][ia], eta, tip, names, t0 + float(t[0])), params


def nice_scale(track: Track, span_m: float = 20.0, share: float = 0.1) -> float:
    """A round deflection scale (1, 2 or 5 times a power of ten) that draws the largest tip
    deflection of the run at about ``share`` of the dipoles' span."""
    peak = float(np.max(np.linalg.norm(track.tip_deflection_body_m, axis=2))) if track.tip_deflection_body_m.size else 0.0
    if peak <= 0:
        return 1.0
    raw = share * span_m / peak
    p = 10.0 ** np.floor(np.log10(raw))
    return float(max(m * p for m in (1, 2, 5) if m * p <= raw))


def _writable(out: Path) -> None:
    if out.suffix.lower() not in FORMATS:
        raise ParameterError(f"--out {out}: allowed a file ending in {' or '.join(FORMATS)}")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        with open(out, "ab"):
            pass
    except OSError as exc:
        raise ParameterError(f"--out {out}: cannot be written ({exc.strerror})") from None


def mp4_encoder() -> str | None:
    """The MP4 encoder on this machine (``ffmpeg`` on the PATH), or None."""
    return shutil.which("ffmpeg")


def animate(track: Track, model, out, speed: float = 10.0, fps: float = 10.0, scale: float | None = None,
            dpi: int = 80, say=print) -> Path:
    """Render ``track`` with the vehicle of ``model`` (a :class:`..visual.scene.SceneModel`)
    into ``out`` (.gif, or .mp4 when an encoder is found: else a GIF beside it, said in one
    line). ``speed``: simulation seconds per second of the animation; ``scale``: the booms'
    deflection factor (None: :func:`nice_scale`). Returns the file written."""
    out = Path(out)
    if not 0 < speed <= 1e5:
        raise ParameterError(f"--speed {speed}: allowed (0, 1e5] simulation seconds per second")
    if not 0 < fps <= 60:
        raise ParameterError(f"fps {fps}: allowed (0, 60]")
    if scale is not None and not 0 <= scale <= 1e5:
        raise ParameterError(f"--scale {scale}: allowed [0, 1e5]")
    if out.suffix.lower() == ".mp4" and mp4_encoder() is None:
        gif = out.with_suffix(".gif")
        say(f"no MP4 encoder on this machine (ffmpeg not on the PATH): writing {gif} instead")
        out = gif
    _writable(out)
    if not model.flexible:
        raise ParameterError("a rigid vehicle: it has no booms to animate")
    if track.modal_coordinates.shape[1] != model.n_modes:
        raise ParameterError(f"the run has {track.modal_coordinates.shape[1]} modal coordinates, the vehicle "
                             f"rebuilt from its parameters {model.n_modes}: not the same vehicle")
    scale = nice_scale(track) if scale is None else float(scale)
    model.scale = scale
    idx = frame_indices(track.t_s, speed, fps)
    from .frames_plot import FramePlot
    fp = FramePlot(track, model, scale, speed, dpi)
    images = (fp.render(int(i)) for i in idx)
    if out.suffix.lower() == ".mp4":
        _write_mp4(images, out, fps, fp.size)
    else:
        _write_gif(images, out, fps)
    fp.close()
    return out


def frame_indices(t_s: np.ndarray, speed: float, fps: float) -> np.ndarray:
    """The sample each frame shows: frame k at simulation time ``k * speed / fps`` (from the
    run's start), the first sample at or after it; the last frame the run's end."""
    n_frames = max(2, int(np.floor(t_s[-1] / speed * fps)) + 1)
    return np.searchsorted(t_s, np.linspace(0.0, t_s[-1], n_frames)).clip(0, t_s.size - 1)


def _write_gif(images, out: Path, fps: float) -> None:
    from PIL import Image
    frames = [Image.fromarray(a[:, :, :3]).quantize(colors=128, method=Image.Quantize.MEDIANCUT) for a in images]
    frames[0].save(out, save_all=True, append_images=frames[1:], duration=int(round(1000 / fps)), loop=0)


def _write_mp4(images, out: Path, fps: float, size: tuple[int, int]) -> None:
    """Raw RGBA frames piped to ffmpeg (H.264, yuv420p: what browsers and players read)."""
    w, h = size
    cmd = [mp4_encoder(), "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgba", "-s", f"{w}x{h}",
           "-r", f"{fps:g}", "-i", "-", "-an", "-vcodec", "libx264", "-pix_fmt", "yuv420p",
           "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", str(out)]
    p = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        for a in images:
            p.stdin.write(np.ascontiguousarray(a).tobytes())
        p.stdin.close()
    except BrokenPipeError:
        pass
    err = p.stderr.read().decode(errors="replace").strip()
    if p.wait() != 0:
        raise ParameterError(f"ffmpeg failed writing {out}: {err.splitlines()[-1] if err else f'exit {p.returncode}'}")


def animate_bag(bag_dir, out, speed: float = 10.0, fps: float = 10.0, scale: float | None = None,
                say=print) -> Path:
    """:func:`animate` of a recorded run (its vehicle rebuilt from the bag's parameters)."""
    from .scene import SceneModel
    track, params = track_from_bag(bag_dir)
    return animate(track, SceneModel(params), out, speed, fps, scale, say=say)
