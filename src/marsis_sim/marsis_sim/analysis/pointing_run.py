"""A run's pointing performance by the ECSS-E-ST-60-10C indices (:mod:`.pointing`), as
``marsis analyze`` reports it and a requirements file states it.

One index of one run is a :class:`PointingSpec`: the index (APE, AKE, MPE, RPE, PDE), the
axis (roll, pitch, yaw, or ``los``: the line of sight of the stated boresight), its window
and separation, the probability and confidence of its temporal interpretation, and, in a
requirement, its bound in arcseconds. ``ros_ws/config/pointing.yaml`` holds the boresight and
the indices every analysis reports; a requirements file's ``pointing:`` list adds its own.
:func:`spec_from_dict` is the one validator of both.

The target attitude of nadir hold is LVLH itself, so the APE is the body's attitude relative
to LVLH (from the published Euler angles, the Z-X-Y sequence). The AKE needs the flight
software's estimate; a run that records none (sensors ``ideal``: the software reads the truth)
has no knowledge error to measure, and the index is not evaluable.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..params import ParameterError, check_number
from .metrics import ARCSEC_RAD
from .pointing import AXIS_INDEX, INDICES, attitude_error_rad, line_of_sight_rad, magnitude, mpe, pde, rpe
from .pointing_stats import INTERPRETATIONS, histogram, quantile_bound, temporal

POINTING_AXES = ("roll", "pitch", "yaw", "los")
SPEC_KEYS = ("index", "axis", "window_s", "separation_s", "probability", "confidence", "interpretation",
             "max_arcsec")


@dataclass(frozen=True)
class PointingSpec:
    index: str
    axis: str
    probability: float = 0.997
    confidence: float = 0.95
    window_s: float | None = None         # MPE, RPE, PDE
    separation_s: float | None = None     # PDE
    max_arcsec: float | None = None       # a requirement's bound
    interpretation: str = "temporal"      # temporal (one run), ensemble or mixed (a campaign's cases)

    @property
    def key(self) -> str:
        """The index's name in the metrics (``RPE_1s_pitch``, ``PDE_10s_60s_los``)."""
        w = "" if self.window_s is None else f"_{self.window_s:g}s"
        sep = "" if self.separation_s is None else f"_{self.separation_s:g}s"
        return f"{self.index}{w}{sep}_{self.axis}"

    @property
    def level_key(self) -> str:
        """The key of the same index asked at a second level beside :attr:`key`'s
        (``APE_los_p99_c95``)."""
        return f"{self.key}_p{100 * self.probability:g}_c{100 * self.confidence:g}"

    def label(self) -> str:
        """The index, its windows and its axis: ``RPE over 1 s, line of sight``."""
        over = "" if self.window_s is None else f" over {self.window_s:g} s"
        apart = "" if self.separation_s is None else f", windows {self.separation_s:g} s apart"
        ax = "line of sight" if self.axis == "los" else self.axis
        return f"{self.index}{over}{apart}, {ax}"

    def name(self) -> str:
        """As a requirement reads: ``RPE over 1 s, pitch, 99.7 % temporal, 95 % confidence``."""
        return (f"{self.label()}, {100 * self.probability:g} % {self.interpretation}, "
                f"{100 * self.confidence:g} % confidence")


def spec_from_dict(d, path, prefix: str) -> PointingSpec:
    """One index of a pointing file or requirement (``path``, at ``prefix`` such as
    ``requirements.pointing[0]``); ParameterError naming the file and the key otherwise."""
    from pathlib import Path
    from ..keycheck import check_keys
    where = f"{path}: {prefix}"
    if not isinstance(d, dict):
        raise ParameterError(f"{where} = {d!r}: a mapping with {', '.join(SPEC_KEYS)}")
    check_keys(Path(path), d, SPEC_KEYS, (prefix,))
    index = d.get("index")
    if index not in INDICES:
        raise ParameterError(f"{where}.index = {index!r}: allowed {', '.join(INDICES)}")
    axis = d.get("axis")
    if axis not in POINTING_AXES:
        raise ParameterError(f"{where}.axis = {axis!r}: allowed {', '.join(POINTING_AXES)}")
    needs_window = index in ("MPE", "RPE", "PDE")
    if needs_window != ("window_s" in d):
        raise ParameterError(f"{where}.window_s: {'required' if needs_window else 'not used'} for {index}")
    if (index == "PDE") != ("separation_s" in d):
        raise ParameterError(f"{where}.separation_s: {'required' if index == 'PDE' else 'not used'} for {index}")
    num = lambda k, lo, hi: check_number(d[k], f"{where}.{k}", lo, hi) if k in d else None   # noqa: E731
    window, sep = num("window_s", 1e-6, 1e7), num("separation_s", 1e-6, 1e7)
    p = num("probability", 1e-9, 1 - 1e-12)
    c = num("confidence", 1e-9, 1 - 1e-12)
    if (p is not None and not 0 < p < 1) or (c is not None and not 0 < c < 1):
        raise ParameterError(f"{where}: probability and confidence: allowed fractions in (0, 1)")
    how = d.get("interpretation", "temporal")
    if how not in INTERPRETATIONS:
        raise ParameterError(f"{where}.interpretation = {how!r}: allowed {', '.join(INTERPRETATIONS)} (temporal: "
                             f"one run's time; ensemble, mixed: over a campaign's cases)")
    return PointingSpec(index, axis, 0.997 if p is None else p, 0.95 if c is None else c, window, sep,
                        num("max_arcsec", 0.0, 1e9), how)


def load_pointing(path=None) -> tuple[np.ndarray, tuple[PointingSpec, ...]]:
    """The boresight [body axes] and the indices of ``ros_ws/config/pointing.yaml``."""
    from ..keycheck import check_keys
    from ..params import config_dir, load_yaml
    from pathlib import Path
    path = Path(path) if path else config_dir() / "pointing.yaml"
    doc = load_yaml(path, "pointing file")
    if not isinstance(doc, dict):
        raise ParameterError(f"{path}: a mapping with boresight_body and indices")
    check_keys(path, doc, ("version", "boresight_body", "indices"))
    b = doc.get("boresight_body")
    if not (isinstance(b, list) and len(b) == 3 and all(isinstance(x, (int, float)) for x in b)
            and np.linalg.norm(b) > 0):
        raise ParameterError(f"{path}: boresight_body = {b!r}: allowed a non-zero 3-vector in body axes")
    specs = doc.get("indices") or []
    if not isinstance(specs, list):
        raise ParameterError(f"{path}: indices: a list")
    return np.asarray(b, float) / np.linalg.norm(b), tuple(spec_from_dict(s, path, f"indices[{i}]")
                                                           for i, s in enumerate(specs))


@lru_cache(maxsize=4)
def default_pointing(path: str | None = None) -> tuple[np.ndarray, tuple[PointingSpec, ...]]:
    """:func:`load_pointing` of the tree's file, read once per process."""
    return load_pointing(path)


def _q_zxy(euler_rad: np.ndarray) -> np.ndarray:
    """Quaternions (n, 4) of ``Rz(pitch) Rx(roll) Ry(yaw)`` (the inverse of the published angles)."""
    r, p, y = (0.5 * euler_rad[:, i] for i in range(3))
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    # qz(p) * qx(r) * qy(y), scalar last
    return np.column_stack([cp * sr * cy - sp * cr * sy, cp * cr * sy + sp * sr * cy,
                            sp * cr * cy + cp * sr * sy, cp * cr * cy - sp * sr * sy])


def _signal(e: np.ndarray, axis: str, boresight: np.ndarray) -> np.ndarray:
    return line_of_sight_rad(e, boresight) if axis == "los" else e[:, AXIS_INDEX[axis]]


def lookup(indices: dict, sp: PointingSpec) -> tuple[str, dict] | tuple[None, None]:
    """The key and entry of :func:`evaluate_indices`' result that measured ``sp`` (its index,
    axis, windows, probability and confidence), or ``(None, None)``."""
    for key in (sp.key, sp.level_key):
        e = indices.get(key)
        if e is not None and (e["index"], e["axis"], e["window_s"], e["separation_s"], e["probability"],
                              e["confidence"]) == (sp.index, sp.axis, sp.window_s, sp.separation_s,
                                                   sp.probability, sp.confidence):
            return key, e
    return None, None


def relative_error_rad(euler_rad: np.ndarray, euler_ref_rad: np.ndarray) -> np.ndarray:
    """(n, 3) the rotation vectors [rad, body axes] of attitudes ``euler_rad`` relative to
    ``euler_ref_rad`` (both the published Z-X-Y angles; NaN rows stay NaN)."""
    return attitude_error_rad(_q_zxy(euler_ref_rad), _q_zxy(euler_rad))


def evaluate_indices(t_s: np.ndarray, euler_rad: np.ndarray, specs, boresight: np.ndarray,
                     euler_est_rad: np.ndarray | None = None, error_rad: np.ndarray | None = None) -> dict:
    """``{key: {"name", "index", "axis", "level_arcsec", "sample_level_arcsec", "probability",
    "confidence", "samples", "independent_samples", "largest_arcsec", "histogram", "detail"}}``:
    ``level_arcsec`` the bound at the confidence, None when not evaluable (``detail`` says why);
    ``sample_level_arcsec`` the plain ``probability``-quantile of the run's own samples (what
    this run did, claimed at no confidence); ``largest_arcsec`` and ``histogram`` (the
    magnitudes' counts, :func:`.pointing_stats.histogram`) what a campaign's ensemble and mixed
    interpretations are read from. An index asked for at two levels (a requirement's probability
    beside pointing.yaml's) is keyed ``<key>_p<percent>_c<percent>`` the second time
    (:func:`lookup` finds either). ``error_rad`` (n, 3): the performance error to measure
    instead of the attitude against LVLH (e.g. one run's attitude against another's)."""
    out = {}
    if error_rad is not None:
        e_p = np.asarray(error_rad, dtype=float)
    else:
        e_p = attitude_error_rad(np.array([0.0, 0.0, 0.0, 1.0]), _q_zxy(euler_rad)) if len(t_s) else np.zeros((0, 3))
    e_k = None
    if euler_est_rad is not None and np.isfinite(euler_est_rad).any():
        e_k = relative_error_rad(euler_est_rad, euler_rad)                 # NaN rows: no estimate
    for s in specs:
        key = s.key
        if key in out and (out[key]["probability"], out[key]["confidence"]) != (s.probability, s.confidence):
            key = s.level_key                                                # the same index at another level
        if key in out:
            continue
        row = {"name": s.name(), "index": s.index, "axis": s.axis, "probability": s.probability,
               "confidence": s.confidence, "window_s": s.window_s, "separation_s": s.separation_s,
               "level_arcsec": None, "sample_level_arcsec": None, "samples": 0, "independent_samples": 0.0,
               "largest_arcsec": None, "histogram": None, "detail": ""}
        out[key] = row
        if s.index == "AKE" and e_k is None:
            row["detail"] = "the run records no on-board estimate (sensors: ideal, the software reads the truth)"
            continue
        if len(t_s) < 2:
            row["detail"] = "the run has fewer than two samples"
            continue
        if s.window_s is not None:
            step = float(np.median(np.diff(t_s)))
            if round(s.window_s / step) < 3:
                row["detail"] = (f"a {s.window_s:g} s window holds {max(1, round(s.window_s / step))} sample(s) at "
                                 f"this run's {step:g} s sampling: it needs three at least")
                continue
        src = e_p
        if s.index == "AKE":                      # the steps with an estimate (it starts after the first
            src = e_k[np.all(np.isfinite(e_k), axis=1)]      # star tracker solution)
        x = _signal(src, s.axis, boresight)
        if s.index == "MPE":
            x = mpe(t_s, x, s.window_s)
        elif s.index == "RPE":
            x = rpe(t_s, x, s.window_s)
        elif s.index == "PDE":
            x = pde(t_s, x, s.window_s, s.separation_s)
        if len(x) == 0:
            row["detail"] = f"the run ({t_s[-1] - t_s[0]:g} s) is shorter than the index's windows"
            continue
        mag = magnitude(x)
        st = temporal(mag, s.probability, s.confidence)
        plain = quantile_bound(mag, s.probability, None)[0]
        row.update(level_arcsec=None if st.level is None else st.level / ARCSEC_RAD, samples=st.samples,
                   independent_samples=round(st.independent, 1), detail=st.detail,
                   sample_level_arcsec=plain / ARCSEC_RAD, largest_arcsec=float(mag.max()) / ARCSEC_RAD,
                   histogram=histogram(mag / ARCSEC_RAD))
    return out
