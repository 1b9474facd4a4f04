"""The metrics of one run, from its bag or from an in-process trajectory (no ROS imports).

Both sources become the same :class:`RunSeries`, so that a recorded run and the in-process
simulation of the same run give the same numbers by construction of the inputs, not of the
analysis. :func:`analyze` returns a plain dict (the JSON layout of ``marsis analyze``):

    {"duration_s", "steps", "dt_s",
     "run": {"planned_duration_s", "end", "end_detail"},
     "disturbance": {"start_s", "end_s", "peak_nm", "planned_end_s", "recorded_end_s"},
     "axes":   {roll|pitch|yaw: {"peak_error_deg", "peak_error_arcsec",
                                 "settling_band_s", "settling_p2p_s",
                                 "oscillation": {"frequency_hz", "damping", "half_amplitude_s",
                                                 "amplitude_deg", "rms_residual_deg",
                                                 "window_s"} | None}},
     "wheels": {name: {"peak_speed_rpm", "peak_momentum_nms", "momentum_change_nms",
                       "saturation_events": [{"kind", "start_s", "end_s", "duration_s", "ongoing"}]}},
     "booms":  {name: {"peak_tip_deflection_m"}},
     "realtime": {"command_latency_s": {"median", "p99", "max"}, "missing_commands",
                  "late_commands"} | None,
     "events": [{"step", "t_s", "severity", "source", "code", "text"}],
     "pointing": {"boresight_body", "indices": {"RPE_1s_pitch": {"name", "index", "axis",
                  "level_arcsec", "sample_level_arcsec", "probability", "confidence", "window_s", "separation_s",
                  "samples", "independent_samples", "detail"}, ...}},
     "fdir": {"failure": {"wheel", "t_s", "step", "kind"} | None,
              "isolations": [{"wheel", "t_s", "step", "code"}], "detected": bool | None,
              "detection_s": float | None, "false_alarms": int},
     "modes": {"transitions": [{"t_s", "from", "to"}], "safe_entered_s", "sun_acquired_s", "acquisition_s"},
     "not_evaluable": {"axes.pitch.settling_band_s": "the run ended at 20.1 s, before ...", ...},
     "thresholds": {...}}

Times are seconds since the start of the run, each an exact decimal of whole nanoseconds;
settling times are counted from the end of the disturbance.

**Not evaluable.** A metric that needs a window the run does not cover is ``None`` (JSON
``null``) and ``not_evaluable`` maps its dotted path to the reason. The response to the
disturbance (peaks, wheel momentum, saturation, boom tips, settling, the oscillation fit)
needs the run to reach the disturbance's end (the planned end from the bag's run record,
else the recorded one, and a disturbance still acting at the last sample is not over); a
settling time needs the signal to stay settled for ``settle_hold_s`` before the run ends
(a signal still outside its band at the end is "not settled when the run ended"); the
oscillation fit needs ``min_fit_window_s`` of samples (and at least 20) from ``fit_delay_s``
after the disturbance, and 1.5 periods of the frequency it finds (a fit that explains less
than ``min_fit_r2`` of the signal's variance found noise: no oscillation, ``None``); the
command latency needs one answered command. A requirement on a metric that is not evaluable
fails.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from ..physics.epoch import sim_ns_array
from .metrics import ARCSEC_RAD, fit_damped_sine, settling_time, settling_time_p2p

AXES = ("roll", "pitch", "yaw")
RPM = 60.0 / (2 * np.pi)
MIN_FIT_SAMPLES = 20
MIN_FIT_PERIODS = 1.5


@dataclass(frozen=True)
class Thresholds:
    """What settling means, and where the oscillation fit starts."""

    band_arcsec: float = 1.0             # |error| <= band about zero ("sub-arc-second")
    p2p_deg: float = 0.002               # peak to peak over one period of the oscillation
    fit_delay_s: float = 10.0            # the fit starts this long after the disturbance ends
    min_amplitude_arcsec: float = 1e-3   # smaller oscillations are not fitted (None)
    settle_hold_s: float = 10.0          # a settling time holds once the signal stayed settled this long
    min_fit_window_s: float = 20.0       # the fit needs at least this much of the run
    min_fit_r2: float = 0.5              # a fit explaining less of the signal is noise: no oscillation
    pointing: tuple = ()                 # ECSS indices beyond pointing.yaml's (a requirement's)


@dataclass
class RunSeries:
    """Samples at the plant's steps (SI units; angles relative to LVLH, Z-X-Y sequence)."""

    t_s: np.ndarray                          # n
    euler_rad: np.ndarray                    # n x 3: roll, pitch, yaw
    wheel_names: tuple
    wheel_speed_rad_s: np.ndarray            # n x N
    wheel_momentum_nms: np.ndarray           # n x N
    torque_saturated: np.ndarray             # n x N bool
    momentum_saturated: np.ndarray           # n x N bool
    boom_names: tuple = ()
    tip_deflection_body_m: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 3)))
    disturbance_t_s: np.ndarray = field(default_factory=lambda: np.zeros(0))   # start of each held step
    disturbance_nm: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    command_latency_s: np.ndarray | None = None   # per answered step (real-time runs)
    missing_commands: int | None = None
    late_commands: int | None = None               # the plant's count (its run-complete line)
    events: list = field(default_factory=list)     # the run's Event messages, as dicts
    euler_est_rad: np.ndarray | None = None        # n x 3: the flight software's estimate, if recorded
    run: dict = field(default_factory=dict)        # the run's record (bag.run_record), {} if none


def _exact(ns: np.ndarray) -> np.ndarray:
    """Seconds from whole nanoseconds, each the nearest double to its decimal."""
    return np.asarray(ns, dtype=np.int64) / 1e9


def _r(x: float) -> float:
    """A derived time [s] to the nanosecond, so that 48.7 prints as 48.7."""
    return float(round(float(x), 9))


def series_from_bag(bag) -> RunSeries:
    """The series of a :class:`~marsis_sim.bag.dataset.Bag` recorded by the launcher."""
    from ..bag.reader import BagError
    for topic in (bag.attitude_topic, "/marsis/wheels"):
        if topic not in bag or not len(bag[topic]):
            raise BagError(f"{bag.path}: no {topic} messages to analyse "
                           f"(topics: {', '.join(sorted(bag.topics)) or 'none'})")
    att, whl = bag[bag.attitude_topic], bag["/marsis/wheels"]
    n = min(len(att), len(whl))
    eul = np.column_stack([att["roll_rad"], att["pitch_rad"], att["yaw_rad"]])[:n]
    s = RunSeries(att.t[:n], eul, tuple(whl["wheel_names"][0]), whl["speed_rad_s"][:n],
                  whl["momentum_nms"][:n], whl["torque_saturated"][:n], whl["momentum_saturated"][:n])
    s.run = bag.run
    if "/marsis/booms" in bag and len(bag["/marsis/booms"]):
        b = bag["/marsis/booms"]
        if b["tip_deflection_body_m.x"].ndim == 2 and b["tip_deflection_body_m.x"].shape[1]:
            s.boom_names = tuple(b["boom_names"][0])
            s.tip_deflection_body_m = b.vector("tip_deflection_body_m")[:n]
    if ESTIMATE_TOPIC in bag and len(bag[ESTIMATE_TOPIC]):
        # the estimates of the steps the run stepped on (0..n-1): the last state's, which no
        # command follows, is not the in-process loop's to make
        s.euler_est_rad = _estimated_euler(bag[ESTIMATE_TOPIC], att.step[:n])
        s.euler_est_rad[n - 1] = np.nan
    if "/marsis/disturbance" in bag and len(bag["/marsis/disturbance"]):
        d = bag["/marsis/disturbance"]
        # the torques applied over the steps (0..n-1): the answer to the last state, which no
        # step follows, reaches the bag or not as the run's end falls (the in-process loop has none)
        keep = np.asarray(d.step) < att.step[n - 1]
        s.disturbance_t_s, s.disturbance_nm = d.t[keep], d.vector("torque_body_nm")[keep]
    if "/marsis/events" in bag and len(bag["/marsis/events"]):
        e = bag["/marsis/events"]
        s.events = [{"step": int(k), "t_s": float(t), "severity": ("info", "warn", "error")[min(int(sv), 2)],
                     "source": src, "code": c, "text": x}
                    for k, t, sv, src, c, x in zip(e.step, e.t, e["severity"], e["source"], e["code"], e["text"])]
    if "/marsis/wheel_cmd" in bag and loop_mode(bag.path) == "realtime":
        s.command_latency_s, s.missing_commands = _latency(att, bag["/marsis/wheel_cmd"])
        from ..bag.summary import loop_stats
        st = loop_stats(bag.path)
        s.late_commands = st.late if st else None
    return s


ESTIMATE_TOPIC = "/marsis/adcs/estimate"


def _estimated_euler(est, steps: np.ndarray) -> np.ndarray:
    """The flight software's estimated Z-X-Y angles at the attitude's ``steps`` (NaN where it
    had no estimate yet, or none was recorded)."""
    q = np.column_stack([est[f"q_lvlh_to_body_est.{c}"] for c in "xyzw"])
    return estimated_euler(np.asarray(est.step), np.asarray(est["valid"], dtype=bool), q, steps)


def estimated_euler(est_steps: np.ndarray, valid: np.ndarray, q_lvlh_to_body_est: np.ndarray,
                    steps: np.ndarray) -> np.ndarray:
    """Estimated Z-X-Y angles (n, 3) at ``steps`` from estimates of ``est_steps`` (their validity
    and quaternions): NaN where there is none. The bag's and the in-process loop's alike."""
    from ..physics.batch import euler_zxy
    out = np.full((np.asarray(steps).size, 3), np.nan)
    q = np.asarray(q_lvlh_to_body_est, dtype=float)[valid]
    if not q.size:
        return out
    e = euler_zxy(q)
    row = {int(k): i for i, k in enumerate(steps)}
    for k, v in zip(np.asarray(est_steps)[valid], e):
        i = row.get(int(k))
        if i is not None:
            out[i] = v
    return out


def loop_mode(bag_path) -> str | None:
    """The plant's loop mode ('lockstep' or 'realtime') from the parameters the launcher
    wrote beside the bag (``launch/plant.run.yaml``); None without them."""
    import yaml
    from pathlib import Path
    p = Path(bag_path)
    f = (p if p.is_dir() else p.parent) / "launch" / "plant.run.yaml"
    try:
        doc = yaml.safe_load(f.read_text())
        return str(doc["plant"]["ros__parameters"]["loop"]["mode"])
    except (OSError, KeyError, TypeError, yaml.YAMLError):
        return None


def _latency(att, cmd) -> tuple[np.ndarray, int]:
    """Wall time from the state of step k to the command for step k, as the recorder received
    them (the publish times it stores are its system-clock receive times): the controller's
    answer time plus the transport once."""
    pub = dict(zip(att.step.tolist(), att.publish_time_ns.tolist()))
    lat = [(p - pub[k]) / 1e9 for k, p in zip(cmd.step.tolist(), cmd.publish_time_ns.tolist()) if k in pub]
    answered = set(cmd.step.tolist())
    missing = sum(1 for k in att.step.tolist()[:-1] if k not in answered)
    return np.array(lat), missing


def series_from_trajectory(tr, wheel_names, boom_names=(), run: dict | None = None) -> RunSeries:
    """The series of an in-process :class:`~marsis_sim.simulate.Trajectory`
    (``run``: its record, as :func:`marsis_sim.bag.run_record.plan` makes it, with ``end``)."""
    # times as the messages stamp them, whole nanoseconds, so that both sources agree exactly
    t_ns = sim_ns_array(tr.t_s)
    t = _exact(t_ns - t_ns[0])
    return RunSeries(t, tr.euler_rad, tuple(wheel_names), tr.wheel_speed_rad_s,
                     tr.wheel_momentum_nms, tr.wheel_torque_saturated, tr.wheel_momentum_saturated,
                     tuple(boom_names), tr.tip_deflection_body_m, t[:tr.disturbance_nm.shape[0]],
                     tr.disturbance_nm, run=dict(run or {}),
                     events=[{**e, "t_s": float(t[e["step"]])} if e["step"] < t.size else dict(e)
                             for e in getattr(tr, "events", [])])


def saturation_events(t: np.ndarray, flag: np.ndarray, kind: str) -> list[dict]:
    """Each run of consecutive saturated samples: it starts at its first saturated sample and
    ends at the first sample after it that is not saturated (``ongoing`` if none)."""
    f = np.asarray(flag, dtype=bool)
    edges = np.diff(np.concatenate([[False], f, [False]]).astype(np.int8))
    starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]
    out = []
    for a, b in zip(starts, ends):
        ongoing = b >= t.size
        t_end = float(t[-1] if ongoing else t[b])
        out.append({"kind": kind, "start_s": float(t[a]), "end_s": t_end,
                    "duration_s": _r(t_end - float(t[a])), "ongoing": bool(ongoing)})
    return out


def disturbance_window(s: RunSeries) -> tuple[float, float, float, bool]:
    """(start, end, peak |torque|, still acting at the last sample) of the recorded
    disturbance; the end is the end of its last nonzero held step (0, 0, 0, False without one)."""
    if s.disturbance_nm.size == 0:
        return 0.0, 0.0, 0.0, False
    mag = np.linalg.norm(s.disturbance_nm, axis=1)
    on = np.nonzero(mag > 0)[0]
    if on.size == 0:
        return 0.0, 0.0, 0.0, False
    ts = s.disturbance_t_s
    if on[-1] + 1 < ts.size:
        end = ts[on[-1] + 1]                      # the start of the first step after it
    else:
        end = ts[on[-1]] + (float(np.median(np.diff(ts))) if ts.size > 1 else 0.0)
    return float(ts[on[0]]), _r(end), float(mag.max()), bool(on[-1] == ts.size - 1)


class _Coverage:
    """What the run covers, and why a metric that needs more is not evaluable."""

    def __init__(self, s: RunSeries, th: Thresholds):
        self.t_end = float(s.t_s[-1]) if s.t_s.size else 0.0
        self.th = th
        d0, d1, self.peak_nm, acting = disturbance_window(s)
        self.recorded_end = d1
        plan = (s.run or {}).get("disturbance")
        self.planned_end = None if not plan else float(plan["end_s"])
        self.start = d0 if not plan or d1 > 0 else float(plan["start_s"])
        self.end = max(d1, self.planned_end or 0.0) if plan else d1
        self.response = None                       # why the response is not evaluable
        if s.t_s.size < 2:
            self.response = f"the run holds {s.t_s.size} sample{'s' if s.t_s.size != 1 else ''} (no step)"
        elif self.planned_end is not None and self.t_end < self.planned_end:
            self.response = (f"the run ended at {_r(self.t_end):g} s, before the disturbance ended at "
                             f"{self.planned_end:g} s")
        elif acting and self.planned_end is None:
            self.response = f"the disturbance was still acting when the run ended at {_r(self.t_end):g} s"
        self.missing: dict[str, str] = {}

    def metric(self, path: str, value, reason: str | None = None):
        """``value``, or None with its reason recorded when the run does not support it."""
        why = reason or self.response
        if why:
            self.missing[path] = why
            return None
        return value

    def settling(self, path: str, value: float, what: str, period_s: float | None):
        """A settling time [s after the disturbance], evaluable once the signal stayed settled
        for ``settle_hold_s`` and for one period of the oscillation left (if one was fitted)."""
        if self.response:
            return self.metric(path, None)
        if np.isnan(value):
            return self.metric(path, None, f"not settled ({what}) when the run ended, "
                                           f"{_r(self.t_end - self.end):g} s after the disturbance ended")
        hold = max(self.th.settle_hold_s, period_s or 0.0)
        held = self.t_end - (self.end + value)
        if held < hold:
            return self.metric(path, None, f"settled ({what}) only {_r(held):g} s before the run ended "
                                           f"(it must hold {hold:.3g} s: settle_hold_s"
                                           f"{' or one period of the oscillation' if period_s else ''})")
        return _r(value)


def _oscillation(t, x, t_from, th: Thresholds, cov: _Coverage, path: str):
    if cov.response:
        return cov.metric(path, None)
    sel = t >= t_from
    window = float(t[-1] - t_from) if sel.any() else 0.0
    if sel.sum() < MIN_FIT_SAMPLES or window < th.min_fit_window_s:
        return cov.metric(path, None, f"the fit window from {_r(t_from):g} s ({th.fit_delay_s:g} s after the "
                                      f"disturbance) to the run's end holds {_r(max(window, 0.0)):g} s and "
                                      f"{int(sel.sum())} samples (min_fit_window_s = {th.min_fit_window_s:g} s, "
                                      f"at least {MIN_FIT_SAMPLES} samples)")
    y = x[sel]
    if np.ptp(y) / 2 < th.min_amplitude_arcsec * ARCSEC_RAD:
        return None                                 # evaluable: nothing left to fit
    try:
        fit = fit_damped_sine(t[sel], y, screen_r2=th.min_fit_r2 / 2)
    except (ValueError, RuntimeError):
        return cov.metric(path, None, "the damped-sinusoid fit did not converge")
    r2 = 1.0 - fit.rms_residual ** 2 / max(float(np.var(y)), 1e-300)
    if r2 < th.min_fit_r2:
        return None                                 # evaluable: no oscillation stands out of the noise
    if fit.frequency_hz * window < MIN_FIT_PERIODS:
        return cov.metric(path, None, f"the fit window of {_r(window):g} s holds {fit.frequency_hz * window:.2g} "
                                      f"periods of the {fit.frequency_hz:.4g} Hz found (at least {MIN_FIT_PERIODS:g})")
    return {"frequency_hz": fit.frequency_hz, "damping": fit.damping,
            "half_amplitude_s": fit.half_amplitude_s, "amplitude_deg": float(np.rad2deg(fit.amplitude)),
            "rms_residual_deg": float(np.rad2deg(fit.rms_residual)), "window_s": _r(window)}


def analyze(s: RunSeries, th: Thresholds = Thresholds()) -> dict:
    """The metrics of one run (layout in the module docstring)."""
    t = s.t_s
    cov = _Coverage(s, th)
    d1 = cov.end
    axes = {}
    dt = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    for i, ax in enumerate(AXES):
        x = s.euler_rad[:, i]
        p = f"axes.{ax}"
        osc = _oscillation(t, x, d1 + th.fit_delay_s, th, cov, f"{p}.oscillation")
        fitted = 1.0 / osc["frequency_hz"] if osc and osc["frequency_hz"] > 0 else None
        period = fitted or 10.0                  # the p-p window: one period (10 s without a fit)
        peak = float(np.abs(x).max()) if x.size else 0.0
        band = settling_time(t, x, d1, th.band_arcsec * ARCSEC_RAD, center=0.0) if t.size > 1 else np.nan
        p2p = settling_time_p2p(t, x, d1, np.deg2rad(th.p2p_deg), period) if t.size > 1 else np.nan
        axes[ax] = {"peak_error_deg": cov.metric(f"{p}.peak_error_deg", float(np.rad2deg(peak))),
                    "peak_error_arcsec": cov.metric(f"{p}.peak_error_arcsec", float(peak / ARCSEC_RAD)),
                    "settling_band_s": cov.settling(f"{p}.settling_band_s", band,
                                                    f"|error| <= {th.band_arcsec:g} arcsec", fitted),
                    "settling_p2p_s": cov.settling(f"{p}.settling_p2p_s", p2p,
                                                   f"peak to peak <= {th.p2p_deg:g} deg over a period", fitted),
                    "oscillation": osc}
    wheels = {}
    for j, name in enumerate(s.wheel_names):
        h = s.wheel_momentum_nms[:, j]
        p = f"wheels.{name}"
        wheels[name] = {
            "peak_speed_rpm": cov.metric(f"{p}.peak_speed_rpm", float(np.abs(s.wheel_speed_rad_s[:, j]).max() * RPM)),
            "peak_momentum_nms": cov.metric(f"{p}.peak_momentum_nms", float(np.abs(h).max())),
            "momentum_change_nms": cov.metric(f"{p}.momentum_change_nms", float(np.abs(h - h[0]).max())),
            "saturation_events": cov.metric(f"{p}.saturation_events",
                                            saturation_events(t, s.torque_saturated[:, j], "torque")
                                            + saturation_events(t, s.momentum_saturated[:, j], "momentum"))}
    booms = {}
    if s.tip_deflection_body_m.size:
        for j, name in enumerate(s.boom_names):
            booms[name] = {"peak_tip_deflection_m": cov.metric(
                f"booms.{name}.peak_tip_deflection_m",
                float(np.linalg.norm(s.tip_deflection_body_m[:, j], axis=1).max()))}
    rt = None
    if s.command_latency_s is not None:
        lat = s.command_latency_s
        rt = {"command_latency_s": ({"median": float(np.median(lat)), "p99": float(np.percentile(lat, 99)),
                                     "max": float(lat.max())} if lat.size else
                                    cov.metric("realtime.command_latency_s", None, "no command answered a recorded state")),
              "missing_commands": int(s.missing_commands or 0), "late_commands": s.late_commands}
    run = s.run or {}
    return {"duration_s": _r(t[-1] - t[0]) if t.size else 0.0, "steps": max(int(t.size - 1), 0), "dt_s": _r(dt),
            "run": {"planned_duration_s": run.get("planned_duration_s"), "end": run.get("end", "unknown"),
                    "end_detail": run.get("end_detail", "" if run else "the bag has no run record")},
            "disturbance": {"start_s": cov.start, "end_s": d1, "peak_nm": cov.peak_nm,
                            "planned_end_s": cov.planned_end, "recorded_end_s": cov.recorded_end},
            "axes": axes, "wheels": wheels, "booms": booms, "realtime": rt, "events": s.events,
            "pointing": pointing_metrics(s, th), "fdir": fdir_metrics(s.events), "modes": modes_metrics(s.events),
            "not_evaluable": cov.missing,
            "thresholds": {**asdict(th), "pointing": [asdict(x) for x in th.pointing]}}   # (as JSON gives it back)


def fdir_metrics(events: list) -> dict:
    """The wheels' FDIR judged from the run's events: the wheel failure the plant reported
    (``wheel_failure``: its wheel, time and kind), the flight software's isolations
    (``fdir_wheel_isolated`` or ``fdir_wheel_unrecoverable``), whether the failed wheel was
    isolated (``detected``; None without a failure), after how long (``detection_s``, from the
    failure's step to the isolation's), and the ``false_alarms``: isolations of a wheel that had
    not failed, or before it did."""
    import re
    name = lambda e: (re.match(r"wheel (\S+)", e["text"]) or [None, None])[1]     # noqa: E731
    fail = next(({"wheel": name(e), "t_s": e["t_s"], "step": e["step"],
                  "kind": (re.search(r"\((\w+)\)", e["text"]) or [None, None])[1]}
                 for e in events if e["code"] == "wheel_failure"), None)
    iso = [{"wheel": name(e), "t_s": e["t_s"], "step": e["step"], "code": e["code"]}
           for e in events if e["code"] in ("fdir_wheel_isolated", "fdir_wheel_unrecoverable")]
    hit = [i for i in iso if fail is not None and i["wheel"] == fail["wheel"] and i["step"] >= fail["step"]]
    return {"failure": fail, "isolations": iso, "detected": None if fail is None else bool(hit),
            "detection_s": _r(hit[0]["t_s"] - fail["t_s"]) if hit else None,
            "false_alarms": len(iso) - len(hit[:1])}


def modes_metrics(events: list) -> dict:
    """The flight software's modes judged from the run's events: each transition ``(t_s, from,
    to)``, when safe mode was entered, and how long the Sun's acquisition took from then
    (``acquisition_s``; None without safe mode or without an acquisition)."""
    import re
    moves = []
    for e in events:
        m = re.match(r"mode (\w+) -> (\w+)", e["text"]) if e["code"] == "mode_change" else None
        if m:
            moves.append({"t_s": e["t_s"], "from": m.group(1), "to": m.group(2)})
    safe = next((m["t_s"] for m in moves if m["to"] == "safe"), None)
    sun = next((e["t_s"] for e in events if e["code"] == "sun_acquired" and safe is not None and e["t_s"] >= safe), None)
    return {"transitions": moves, "safe_entered_s": safe, "sun_acquired_s": sun,
            "acquisition_s": _r(sun - safe) if sun is not None else None}


def pointing_metrics(s: RunSeries, th: Thresholds) -> dict:
    """The ECSS indices of ``ros_ws/config/pointing.yaml`` and of ``th.pointing``
    (:mod:`.pointing_run`): ``{"boresight_body", "indices": {key: {...}}}``."""
    from .pointing_run import default_pointing, evaluate_indices
    boresight, specs = default_pointing()
    specs = tuple(dict.fromkeys(specs + tuple(th.pointing)))
    return {"boresight_body": boresight.tolist(),
            "indices": evaluate_indices(s.t_s, s.euler_rad, specs, boresight, s.euler_est_rad)}
