"""The plant's arithmetic outside the integrator, written once for arrays of cases (no ROS).

Every function takes arrays with a leading case axis ``B``: the plant node and the scalar
:class:`~.plant_model.PlantModel` are a batch of one, a campaign steps many cases at once
(:class:`PlantBatch`). The arithmetic is the same element by element whatever ``B``: only
correctly rounded operations on arrays (``+ - * /``, ``sqrt``, comparisons), sums in a fixed
order written out (no BLAS product, whose summation order depends on the shapes), and the
transcendental functions from :mod:`math`, one element at a time. So a case stepped in a
batch of 32 and the same case in the plant node give the same numbers, bit for bit.
"""
from __future__ import annotations

import functools
import math

import numpy as np

from .orbit import OrbitSample
from .outputs import PlantOutputs, WheelLimitReport

SAMPLE = 16                   # the orbit sample's columns in a compiled output row (vehicle/plant_step.h)



@functools.lru_cache(maxsize=8)
def row_columns(N: int, ny: int) -> dict:
    """The columns of a compiled output row of ``ny`` values for ``N`` wheels (the one Python
    statement of ``vehicle/plant_step.h``'s layout)."""
    so = ny - SAMPLE
    return {"q_lvlh": slice(0, 4), "euler": slice(4, 7), "omega_lvlh": slice(7, 10), "speed": slice(10, 10 + N),
            "momentum": slice(10 + N, 10 + 2 * N), "h_body": slice(10 + 2 * N, 13 + 2 * N),
            "tips": slice(13 + 2 * N, so), "sample": slice(so, ny), "lvlh_rate": so + 8}


def _y(name):
    return lambda X, Y, F, N, d: Y[..., row_columns(N, Y.shape[-1])[name]]


#: The arrays of :meth:`BatchOutputs.compiled` as views of the compiled step's state X, flags F
#: and output rows Y (N wheels)
_VIEWS = {
    "q_mci_to_body": lambda X, Y, F, N, d: X[:, 0:4],
    "q_lvlh_to_body": _y("q_lvlh"),
    "omega_body_mci_rad_s": lambda X, Y, F, N, d: X[:, 4:7],
    "wheel_speed_rad_s": _y("speed"),
    "wheel_momentum_nms": _y("momentum"),
    "wheel_torque_saturated": lambda X, Y, F, N, d: F[:, 0],
    "wheel_momentum_saturated": lambda X, Y, F, N, d: F[:, 1],
    "modal_coordinates": lambda X, Y, F, N, d: X[:, d["_eta"]],
    "modal_rates": lambda X, Y, F, N, d: X[:, d["_eta_dot"]],
    "lvlh_rate_rad_s": _y("lvlh_rate"),
    "_samples": _y("sample"),
}


def rows_dot(M: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``M @ v`` per case, summed in index order: ``M`` (B, r, c) or (r, c), ``v`` (B, c)."""
    M = np.asarray(M)
    if M.ndim == 2:
        M = M[None]
    out = M[:, :, 0] * v[:, 0, None]
    for j in range(1, M.shape[2]):
        out = out + M[:, :, j] * v[:, j, None]
    return out


def motor_request(u: np.ndarray, d_wheels: np.ndarray | None, A_pinv: np.ndarray) -> np.ndarray:
    """The motor torques asked of the wheels: the flight software's ``u`` (B, N) less a
    disturbance routed through them, ``pinv(A) d`` (B, 3)."""
    u = np.array(u, dtype=float)
    return u if d_wheels is None else u - rows_dot(A_pinv, np.asarray(d_wheels, dtype=float))


def wheel_speed(h: np.ndarray, omega: np.ndarray, A: np.ndarray, Js) -> np.ndarray:
    """Each wheel's spin rate relative to the bus, ``h / Js - A^T omega`` (B, N), from the
    absolute axial momenta ``h`` (B, N) and the body rate ``omega`` (B, 3)."""
    A = np.asarray(A) if np.ndim(A) == 3 else np.asarray(A)[None]
    At_om = A[:, 0, :] * omega[:, 0, None] + A[:, 1, :] * omega[:, 1, None] + A[:, 2, :] * omega[:, 2, None]
    return h / Js - At_om


def wheel_limits(h_rel: np.ndarray, u_request: np.ndarray, t_max, h_max, dt: float):
    """``(applied, torque_saturated, momentum_saturated)`` (B, N each): the request clipped to
    the torque limit, then to what keeps each wheel's relative momentum within the momentum
    limit over the next step ``dt``."""
    t_max, h_max = np.asarray(t_max, dtype=float), np.asarray(h_max, dtype=float)
    u = np.minimum(np.maximum(u_request, -t_max), t_max)
    lo = np.minimum((-h_max - h_rel) / dt, 0.0)
    hi = np.maximum((h_max - h_rel) / dt, 0.0)
    um = np.minimum(np.maximum(u, lo), hi)
    return um, np.abs(u_request) > t_max, (um != u) | (np.abs(h_rel) >= h_max * (1 - 1e-9))


def lvlh_attitude(q_ml: np.ndarray, q_mb: np.ndarray) -> np.ndarray:
    """``q_lvlh_to_body = conj(q_mci_to_lvlh) * q_mci_to_body`` (B, 4), scalar part >= 0."""
    a, b, c, d = q_ml[:, 0], q_ml[:, 1], q_ml[:, 2], q_ml[:, 3]
    e, f, g, h = q_mb[:, 0], q_mb[:, 1], q_mb[:, 2], q_mb[:, 3]
    q = np.stack([d * e - a * h - b * g + c * f, d * f - b * h - c * e + a * g,
                  d * g - c * h - a * f + b * e, d * h + a * e + b * f + c * g], axis=1)
    return np.where(q[:, 3:4] < 0, -q, q)


def quat_product(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product ``p * q`` of scalar-last quaternions, per case (B, 4)."""
    px, py, pz, pw = p[:, 0], p[:, 1], p[:, 2], p[:, 3]
    qx, qy, qz, qw = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    out = np.empty((p.shape[0], 4))
    out[:, 0] = pw * qx + px * qw + py * qz - pz * qy
    out[:, 1] = pw * qy - px * qz + py * qw + pz * qx
    out[:, 2] = pw * qz + px * qy - py * qx + pz * qw
    out[:, 3] = pw * qw - px * qx - py * qy - pz * qz
    return out


def euler_zxy(q: np.ndarray) -> np.ndarray:
    """(roll, pitch, yaw) [rad] of the intrinsic Z-X-Y sequence, per case (B, 3). (The
    compiled module does the same arithmetic with the same libm functions, when built.)"""
    from .vehicle.kernel import _etdrk4
    if _etdrk4 is not None and q.shape[0] > 1:      # pragma: no mutate (tests/test_kernel.py)
        qc = np.ascontiguousarray(q, dtype=float)
        out = np.empty((q.shape[0], 3))
        _etdrk4.euler_zxy(q.shape[0], qc, out)
        return out
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    s = np.minimum(np.maximum(2 * (y * z + x * w), -1.0), 1.0)
    p1, p2 = -2 * (x * y - z * w), 1 - 2 * (x * x + z * z)
    y1, y2 = -2 * (x * z - y * w), 1 - 2 * (x * x + y * y)
    return np.array([[math.asin(a), math.atan2(b, c), math.atan2(d, e)]
                     for a, b, c, d, e in zip(s.tolist(), p1.tolist(), p2.tolist(), y1.tolist(), y2.tolist())])


def body_rate_lvlh(omega: np.ndarray, q_lb: np.ndarray, n: np.ndarray) -> np.ndarray:
    """The body rate relative to LVLH (B, 3): ``omega`` less the LVLH rate ``n`` about LVLH z,
    in body axes (the third row of ``dcm(q_lb)``)."""
    qx, qy, qz, qw = q_lb[:, 0], q_lb[:, 1], q_lb[:, 2], q_lb[:, 3]
    r20, r21, r22 = 2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)
    return omega - np.stack([n * r20, n * r21, n * r22], axis=1)


def tip_deflection(T: np.ndarray, eta: np.ndarray) -> np.ndarray:
    """The booms' tip displacements (body axes) ``T @ eta`` summed over the modes in index
    order: ``T`` (3 booms, modes), ``eta`` (..., modes) -> (..., 3 booms)."""
    # the same order, the same bits, two ways: a running sum (sequential by definition; a
    # twelfth of the loop's cost for one case, np.add.reduce or a product would sum in another
    # order), and for large batches the loop over the modes (the running sum's intermediate
    # array costs more there: 2.5 times at 256 cases)
    if T.shape[1] == 0:                      # no mode (the booms held rigid): no deflection
        return np.zeros(eta.shape[:-1] + (T.shape[0],))
    if eta.size <= 64 * T.shape[1]:
        return np.cumsum(eta[..., :, None] * T.T, axis=-2)[..., -1, :]
    out = T[:, 0] * eta[..., 0, None]
    for k in range(1, T.shape[1]):
        out = out + T[:, k] * eta[..., k, None]
    return out


class BatchOutputs:
    """What the plant publishes for each of B cases at one step (arrays with a case axis;
    :meth:`case` gives one case's :class:`~.outputs.PlantOutputs`). What the flight
    software does not need (Euler angles, the body rate relative to LVLH, the wheels' body
    momentum, the boom tips) is computed when first read."""

    def __init__(self, t_s, orbits, q_mci_to_body, q_lvlh_to_body, omega_body_mci_rad_s, wheel_speed_rad_s,
                 wheel_momentum_nms, applied, t_sat, m_sat, wheel_axes_body, boom_names, tip_matrices,
                 modal_coordinates, modal_rates, lvlh_rate):
        self.t_s = t_s
        self.q_mci_to_body, self.q_lvlh_to_body, self.omega_body_mci_rad_s = q_mci_to_body, q_lvlh_to_body, \
            omega_body_mci_rad_s
        self.wheel_speed_rad_s, self.wheel_momentum_nms = wheel_speed_rad_s, wheel_momentum_nms
        self.wheel_applied_torque_nm, self.wheel_torque_saturated, self.wheel_momentum_saturated = applied, t_sat, m_sat
        self.wheel_axes_body, self.boom_names, self._tips = wheel_axes_body, boom_names, tip_matrices
        self.modal_coordinates, self.modal_rates = modal_coordinates, modal_rates
        self.lvlh_rate_rad_s = lvlh_rate
        self._orbits = orbits
        self._lazy: dict = {}

    @classmethod
    def compiled(cls, t_s, X, applied, F, Y, A, boom_names, eta, eta_dot) -> "BatchOutputs":
        """The outputs of the compiled plant step (:class:`.vehicle.kernel.CompiledPlant`): its
        state ``X``, applied torques, flags ``F`` and output rows ``Y`` (columns:
        ``vehicle/plant_step.h``), each array a view of them made when first read."""
        o = cls.__new__(cls)
        o.__dict__ = {"t_s": t_s, "_X": X, "_Y": Y, "_F": F, "wheel_applied_torque_nm": applied,
                      "wheel_axes_body": A, "boom_names": boom_names, "_eta": eta, "_eta_dot": eta_dot,
                      "_orbits": None, "_tips": None, "_lazy": {}, "_replaced": False}
        return o

    def __getattr__(self, name):
        """An array of the compiled step's outputs, as a view of its rows (made once)."""
        d = self.__dict__
        view = _VIEWS.get(name)
        if view is None or "_Y" not in d:
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
        v = d[name] = view(d["_X"], d["_Y"], d["_F"], d["wheel_applied_torque_nm"].shape[1], d)
        return v

    @property
    def orbits(self) -> list:
        """Each case's :class:`~.orbit.OrbitSample` (made from the compiled step's rows when first read)."""
        if self._orbits is None:
            self._orbits = [self.orbit(b) for b in range(len(self.t_s))]
        return self._orbits

    def orbit(self, b: int):
        """Case ``b``'s :class:`~.orbit.OrbitSample`."""
        if self._orbits is not None:
            return self._orbits[b]
        s = self._samples[b]
        return OrbitSample(s[0:3], s[3:6], float(s[6]), float(s[7]), float(s[8]), float(s[9]), s[12:16])

    def _get(self, name, make):
        v = self._lazy.get(name)
        if v is None:
            v = self._lazy[name] = make()
        return v

    def replace(self, **arrays) -> "BatchOutputs":
        """A copy with other attitude arrays (a sensed attitude); derived ones are then
        derived from these (or given)."""
        o = BatchOutputs.__new__(BatchOutputs)
        o.__dict__.update(self.__dict__)
        o._lazy = {k: arrays.pop(k) for k in list(arrays) if k in ("euler_rad", "omega_body_lvlh_rad_s")}
        o.__dict__.update(arrays)
        o.__dict__["_replaced"] = True
        return o

    @property
    def euler_rad(self) -> np.ndarray:
        return self._get("euler_rad", lambda: self._row("euler") if self._rows else euler_zxy(self.q_lvlh_to_body))

    @property
    def omega_body_lvlh_rad_s(self) -> np.ndarray:
        return self._get("omega_body_lvlh_rad_s", lambda: self._row("omega_lvlh") if self._rows else
                         body_rate_lvlh(self.omega_body_mci_rad_s, self.q_lvlh_to_body, self.lvlh_rate_rad_s))

    @property
    def wheel_momentum_body_nms(self) -> np.ndarray:
        return self._get("h_body", lambda: self._row("h_body") if self._rows else
                         rows_dot(self.wheel_axes_body, self.wheel_momentum_nms))

    @property
    def _rows(self) -> bool:
        """The compiled step's rows hold the derived arrays (not replaced by a sensed attitude)."""
        return "_Y" in self.__dict__ and not self.__dict__["_replaced"]

    def _row(self, name: str) -> np.ndarray:
        return self._Y[:, row_columns(self.wheel_applied_torque_nm.shape[1], self._Y.shape[1])[name]]

    @property
    def boom_tip_deflection_body_m(self) -> np.ndarray:
        def tips():
            B = self.modal_coordinates.shape[0]
            if "_Y" in self.__dict__:
                return self._row("tips").reshape(B, -1, 3)
            if self._tips is None:
                return np.zeros((B, 0, 3))
            return np.stack([tip_deflection(T, self.modal_coordinates[b]) for b, T in enumerate(self._tips)]
                            ).reshape(B, -1, 3)
        return self._get("tips", tips)

    @property
    def lvlh_accel_rad_s2(self) -> np.ndarray:
        if self._orbits is None:
            return self._samples[:, 9]
        return np.array([o.lvlh_accel_rad_s2 for o in self.orbits])

    def case(self, b: int):
        """Case ``b`` as a :class:`~.outputs.PlantOutputs` (views of these arrays)."""
        if self._rows:                            # straight from the compiled step's rows
            x, y, f = self._X[b], self._Y[b], self._F[b]
            c = row_columns(self.wheel_applied_torque_nm.shape[1], y.size)
            s = y[c["sample"]]
            return PlantOutputs(float(self.t_s[b]), OrbitSample(s[0:3], s[3:6], float(s[6]), float(s[7]), float(s[8]),
                                                                float(s[9]), s[12:16]),
                                x[0:4], y[c["q_lvlh"]], x[4:7], y[c["omega_lvlh"]], tuple(y[c["euler"]].tolist()),
                                y[c["speed"]], y[c["momentum"]], self.wheel_applied_torque_nm[b], f[0], f[1],
                                y[c["h_body"]], self.boom_names, y[c["tips"]].reshape(-1, 3),
                                x[self._eta], x[self._eta_dot], self.wheel_axes_body[b])
        return PlantOutputs(float(self.t_s[b]), self.orbit(b), self.q_mci_to_body[b], self.q_lvlh_to_body[b],
                            self.omega_body_mci_rad_s[b], self.omega_body_lvlh_rad_s[b],
                            tuple(self.euler_rad[b].tolist()), self.wheel_speed_rad_s[b], self.wheel_momentum_nms[b],
                            self.wheel_applied_torque_nm[b], self.wheel_torque_saturated[b],
                            self.wheel_momentum_saturated[b], self.wheel_momentum_body_nms[b], self.boom_names,
                            self.boom_tip_deflection_body_m[b], self.modal_coordinates[b], self.modal_rates[b],
                            self.wheel_axes_body[b])


def outputs(models, X: np.ndarray, applied, t_sat, m_sat) -> BatchOutputs:
    """The outputs of B plants (``models``, each a :class:`~.plant_model.PlantModel`) in the
    states ``X`` (B, nx) with their last wheel-limit reports."""
    m0 = models[0]
    orbits = []
    shared = {}
    for m in models:                       # one Kepler solve per distinct orbit and time
        key = (id(m.orbit) if m.orbit_key is None else m.orbit_key, m.t)
        o = shared.get(key)
        if o is None:
            o = shared[key] = m.orbit.sample(m.t)
        orbits.append(o)
    q_mb, om = X[:, 0:4], X[:, 4:7]
    N = m0.n_wheels
    q_ml = np.array([o.q_mci_to_lvlh for o in orbits])
    q_lb = lvlh_attitude(q_ml, q_mb)
    n = np.array([o.lvlh_rate_rad_s for o in orbits])
    A = np.stack([m.wheels.axes_body for m in models])
    Js = np.array([m.wheels.spin_inertia_kgm2 for m in models])[:, None]
    speed = wheel_speed(X[:, 7:7 + N], om, A, Js)
    if m0.flexible:
        sc = m0.sc
        eta, eta_dot = X[:, sc.eta_slice], X[:, sc.eta_dot_slice]
        tips, names = [m.sc.vehicle.tip_matrix for m in models], sc.vehicle.boom_names
    else:
        eta = eta_dot = np.zeros((len(models), 0))
        tips, names = None, ()
    return BatchOutputs(np.array([m.t for m in models]), orbits, q_mb, q_lb, om, speed, Js * speed, applied, t_sat,
                        m_sat, A, names, tips, eta, eta_dot, n)


def advance(models, dt: float, U: np.ndarray, DW: np.ndarray | None = None, DE: np.ndarray | None = None,
            batch_step=None) -> None:
    """Step B plants (each a :class:`~.plant_model.PlantModel`, its state in ``.x``) by ``dt``
    with the motor torques ``U`` (B, N) and the disturbances through the wheels ``DW`` and on
    the bus ``DE`` (B, 3, or None) held: the wheel requests, their limits, a failed wheel's
    torques, then each plant's integrator (``batch_step``: one compiled call for all, else
    each plant's own). Sets each plant's ``x``, ``t`` and ``last_limits``."""
    m0 = models[0]
    N = m0.n_wheels
    X = np.stack([m.x for m in models]) if len(models) > 1 else m0.x[None]
    A_pinv = np.stack([m.A_pinv for m in models])
    ureq = motor_request(U, DW, A_pinv)
    A = np.stack([m.wheels.axes_body for m in models])
    Js = np.array([m.wheels.spin_inertia_kgm2 for m in models])[:, None]
    h_rel = Js * wheel_speed(X[:, 7:7 + N], X[:, 4:7], A, Js)
    t_max = np.array([m.wheels.max_torque_nm for m in models])[:, None]
    h_max = np.array([m.wheels.max_momentum_nms for m in models])[:, None]
    applied, t_sat, m_sat = wheel_limits(h_rel, ureq, t_max, h_max, dt)
    for b, m in enumerate(models):
        wf = m.wheel_failure
        if wf is not None and wf.active(m.t):
            applied[b] = wf.torques(applied[b], h_rel[b], dt, m.t)
    TAU = np.zeros((len(models), 3)) if DE is None else np.asarray(DE, dtype=float)
    if batch_step is not None:                # pragma: no mutate (the compiled path: tests/test_batch.py)
        Xn = X
        h = dt / m0.substeps
        for i in range(m0.substeps):
            Xn = batch_step(Xn, np.array([m.t + i * h for m in models]), applied, TAU)
    else:
        Xn = None
    for b, m in enumerate(models):
        rep = WheelLimitReport(applied[b], t_sat[b], m_sat[b])
        for a in (rep.applied_nm, rep.torque_saturated, rep.momentum_saturated):
            a.flags.writeable = False             # shared by the plant's outputs
        tau = tuple(TAU[b].tolist())
        x = Xn[b] if Xn is not None else m.integrate(dt, rep.applied_nm, tau)
        if Xn is not None:
            m._tau_dist = tau
        x = np.array(x)
        x.flags.writeable = False                 # outputs() hands out views of it
        m.x, m.last_limits = x, rep
        m.t += dt


class PlantBatch:
    """B plants stepped together (a campaign's cases): the arithmetic of :func:`advance` and
    :func:`outputs` on arrays it keeps (states, times, the wheels' constants), with one
    compiled call for the integrators when every plant has the compiled step; each case's
    numbers are those of its plant stepped alone. The plants' own states are not kept up to
    date while it steps (:meth:`sync` sets them)."""

    def __init__(self, models):
        self.models = ms = list(models)
        m0 = ms[0]
        if any(m.n_wheels != m0.n_wheels or m.x.size != m0.x.size or m.substeps != m0.substeps
               or m.flexible != m0.flexible for m in ms):
            raise ValueError("a plant batch needs plants of one layout (model, wheels, modes, substeps)")
        self.B, self.N = len(ms), m0.n_wheels
        self.X = np.stack([m.x for m in ms])
        self.t = np.array([m.t for m in ms])
        self.A = np.stack([m.wheels.axes_body for m in ms])
        self.A_pinv = np.stack([m.A_pinv for m in ms])
        self.Js = np.array([m.wheels.spin_inertia_kgm2 for m in ms])[:, None]
        self.t_max = np.array([m.wheels.max_torque_nm for m in ms])[:, None]
        self.h_max = np.array([m.wheels.max_momentum_nms for m in ms])[:, None]
        self.failures = [(b, m.wheel_failure) for b, m in enumerate(ms) if m.wheel_failure is not None]
        self.applied = np.zeros((self.B, self.N))
        self.t_sat = np.zeros((self.B, self.N), dtype=bool)
        self.m_sat = np.zeros((self.B, self.N), dtype=bool)
        for b, m in enumerate(ms):
            lim = m.last_limits
            self.applied[b], self.t_sat[b], self.m_sat[b] = lim.applied_nm, lim.torque_saturated, lim.momentum_saturated
        keys = [(m.orbit_key, m.t0) for m in ms]
        self.one_orbit = len(set(keys)) == 1 and len({m.t for m in ms}) == 1
        if m0.flexible:
            sc = m0.sc
            self.eta, self.eta_dot = sc.eta_slice, sc.eta_dot_slice
            self.tips = [m.sc.vehicle.tip_matrix for m in ms]
            self.names = sc.vehicle.boom_names
        else:
            self.names = ()
        self._steps: dict = {}
        self._plants: dict = {}
        self._Y = None
        self.reference = False       # True: the Python arithmetic (the compiled plant step's reference)

    def _batch_step(self, dt: float):
        h = dt / self.models[0].substeps
        bs = self._steps.get(h)
        if bs is None and h not in self._steps:
            if not all(m._kernel is not None for m in self.models):
                self._steps[h] = None
                return None
            from .vehicle.kernel import BatchStep
            bs = self._steps[h] = BatchStep([m.compiled_step(h) for m in self.models], self._shared())
        return bs

    def _shared(self) -> bool:
        return len({id(m.sc) for m in self.models}) == 1      # one model: one set of matrices

    def _compiled(self, dt: float):
        """The compiled plant step for ``dt`` (:class:`.vehicle.kernel.CompiledPlant`), where
        every plant has the compiled step; else None."""
        cp = self._plants.get(dt)
        if cp is None and dt not in self._plants:
            # pragma: no mutate start (the compiled path: tests/test_plant_step.py holds it to the reference)
            if not all(m._kernel is not None for m in self.models):
                self._plants[dt] = None
                return None
            from .vehicle.kernel import CompiledPlant
            cp = self._plants[dt] = CompiledPlant(self.models, dt, self._shared())
            # pragma: no mutate end
        return cp

    def prepare(self, dt: float) -> None:
        for m in self.models:
            m.prepare(dt)
        if not self.reference:
            self._compiled(dt)

    def step(self, dt: float, U, DW=None, DE=None) -> None:
        """:func:`advance` on the batch's arrays (in one compiled call where every plant has the
        compiled step: :class:`.vehicle.kernel.CompiledPlant`, the same numbers)."""
        cp = None if self.reference else self._compiled(dt)
        if cp is not None:                      # pragma: no mutate (tests/test_plant_step.py)
            self.X, self.t, self.applied, F, self._Y = cp.step(self.X, self.t, U, DW, DE)
            self.t_sat, self.m_sat = F[:, 0], F[:, 1]
            self._F = F
            return
        self._Y = None
        N, X = self.N, self.X
        ureq = motor_request(U, DW, self.A_pinv)
        h_rel = self.Js * wheel_speed(X[:, 7:7 + N], X[:, 4:7], self.A, self.Js)
        applied, t_sat, m_sat = wheel_limits(h_rel, ureq, self.t_max, self.h_max, dt)
        for b, wf in self.failures:
            if wf.active(float(self.t[b])):
                applied[b] = wf.torques(applied[b], h_rel[b], dt, float(self.t[b]))
        TAU = np.zeros((self.B, 3)) if DE is None else np.asarray(DE, dtype=float)
        bs = self._batch_step(dt)
        h = dt / self.models[0].substeps
        if bs is not None:                      # pragma: no mutate (the compiled path: tests/test_batch.py)
            Xn = X
            for i in range(self.models[0].substeps):
                Xn = bs(Xn, self.t + i * h, applied, TAU)
        else:                                   # each plant's own integrator, as it steps alone
            Xn = np.empty_like(X)
            for b, m in enumerate(self.models):
                m.x, m.t = X[b], float(self.t[b])
                Xn[b] = m.integrate(dt, applied[b], tuple(TAU[b].tolist()))
        self.X, self.applied, self.t_sat, self.m_sat = Xn, applied, t_sat, m_sat
        self.t = self.t + dt
        if bs is None:
            for m, t in zip(self.models, self.t.tolist()):
                m.t = t

    def outputs(self) -> BatchOutputs:
        """:func:`outputs` on the batch's arrays."""
        ms, X = self.models, self.X
        if self._Y is None and not self.reference and ms[0].flexible and self._plants:
            cp = next(iter(self._plants.values()))
            if cp is not None:                  # pragma: no mutate (tests/test_plant_step.py)
                self._Y = cp.outputs(X, self.t)
                self._F = np.stack([self.t_sat, self.m_sat], axis=1)
        if self._Y is not None:                 # pragma: no mutate (tests/test_plant_step.py)
            return BatchOutputs.compiled(self.t.copy(), X, self.applied, self._F, self._Y, self.A, self.names,
                                         self.eta, self.eta_dot)
        if self.one_orbit:
            o = ms[0].orbit.sample(float(self.t[0]))
            orbits = [o] * self.B
            q_ml = np.broadcast_to(o.q_mci_to_lvlh, (self.B, 4))
            n = np.full(self.B, o.lvlh_rate_rad_s)
        else:
            orbits = [m.orbit.sample(float(t)) for m, t in zip(ms, self.t)]
            q_ml = np.array([o.q_mci_to_lvlh for o in orbits])
            n = np.array([o.lvlh_rate_rad_s for o in orbits])
        q_mb, om = X[:, 0:4], X[:, 4:7]
        q_lb = lvlh_attitude(q_ml, q_mb)
        speed = wheel_speed(X[:, 7:7 + self.N], om, self.A, self.Js)
        if ms[0].flexible:
            eta, eta_dot, tips, names = X[:, self.eta], X[:, self.eta_dot], self.tips, self.names
        else:
            eta = eta_dot = np.zeros((self.B, 0))
            tips, names = None, ()
        return BatchOutputs(self.t.copy(), orbits, q_mb, q_lb, om, speed, self.Js * speed, self.applied, self.t_sat,
                            self.m_sat, self.A, names, tips, eta, eta_dot, n)

    def sync(self) -> None:
        """Each plant's own state, time and wheel-limit report set to the batch's."""
        for b, m in enumerate(self.models):
            x = self.X[b].copy()
            x.flags.writeable = False
            m.x, m.t = x, float(self.t[b])
            m.last_limits = WheelLimitReport(self.applied[b].copy(), self.t_sat[b].copy(), self.m_sat[b].copy())
