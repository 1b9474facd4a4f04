"""A disk cache of the flexible vehicle's equations of motion (its modes, hybrid matrices and
the exponential integrator's stage matrices), so that a run's start does not redo ~0.4 s of
eigen-solutions and matrix exponentials it did before (issue #7, the fixed cost of a run).

The key is the SHA-256 of the pickled ``VehicleParams`` (every number the model is built
from), of the source of every module of ``marsis_sim.physics`` and of the numerical libraries
and processor kernels that solve it (:func:`numerics`): a change of parameters, of the physics
code or of the kind of machine is a new key. Files live in ``<system temp>/marsis_cache_<uid>/``, are
written atomically, and hold a pickle (plain numpy arrays and dataclasses: a cached model is
bit-identical to a fresh one, tested); the last few models also stay in this process's
memory (a campaign builds many plants of one vehicle). ``MARSIS_CACHE=0`` turns both off,
``MARSIS_CACHE=memory`` the disk.
A cache file that cannot be read is ignored and rebuilt.
"""
from __future__ import annotations

import hashlib
import os
import pickle
import tempfile
from collections import OrderedDict
from functools import lru_cache
from pathlib import Path

KEEP = 16


def enabled() -> bool:
    """Any caching (``MARSIS_CACHE`` not ``0``)."""
    return os.environ.get("MARSIS_CACHE", "1") != "0"


def on_disk() -> bool:
    """Caching on disk too (``MARSIS_CACHE=memory``: this process's memory only)."""
    return os.environ.get("MARSIS_CACHE", "1") not in ("0", "memory")


def cache_dir() -> Path:
    return Path(tempfile.gettempdir()) / f"marsis_cache_{os.getuid()}"


@lru_cache(maxsize=1)
def _source_hash() -> str:
    root = Path(__file__).resolve().parents[1]          # marsis_sim/physics
    h = hashlib.sha256()
    for f in sorted(root.rglob("*.py")):
        h.update(f.relative_to(root).as_posix().encode())
        h.update(f.read_bytes())
    return h.hexdigest()


@lru_cache(maxsize=1)
def numerics() -> str:
    """What a model's last bits depend on besides its parameters and code: the machine, the
    numpy and scipy releases, the SIMD features numpy dispatches to and the BLAS kernel
    OpenBLAS chose for this processor (``OPENBLAS_CORETYPE`` included). A model solved with
    the Haswell kernels differs from one solved with SkylakeX's in the last bits, so a cache
    shared with, or carried to, another kind of processor must never hand one to the other: a
    run would then differ from an in-process case that solved its own (a CI machine saw
    that)."""
    import ctypes
    import platform
    from importlib.metadata import version
    import numpy as np
    try:
        from numpy._core._multiarray_umath import __cpu_features__ as features
    except ImportError:                                      # (numpy < 2)
        from numpy.core._multiarray_umath import __cpu_features__ as features
    cores = []
    try:              # numpy's own OpenBLAS (ILP64, loaded with numpy): the same in every process,
        with open("/proc/self/maps") as fh:      # whether scipy's has been loaded yet or not
            libs = sorted({ln.split()[-1] for ln in fh if "openblas" in ln.lower() and ln.rstrip().endswith(".so")})
    except OSError:
        libs = []
    for lib in libs:
        try:
            so = ctypes.CDLL(lib)
        except OSError:
            continue
        for name in ("scipy_openblas_get_corename64_", "openblas_get_corename64_"):
            f = getattr(so, name, None)
            if f is not None:
                f.restype = ctypes.c_char_p
                cores.append(f().decode())
                break
        if cores:
            break
    on = sorted(k for k, v in features.items() if v)
    return "|".join([platform.machine(), np.__version__, version("scipy"), ",".join(cores) or platform.processor(),
                     ",".join(on)])


def key(vehicle_params) -> str:
    h = hashlib.sha256(pickle.dumps(vehicle_params, protocol=4))
    h.update(_source_hash().encode())
    h.update(numerics().encode())
    return h.hexdigest()[:32]


_memory: "OrderedDict[str, object]" = OrderedDict()    # this process's most recent models
IN_MEMORY = 8


def load(k: str):
    """The cached object of key ``k`` (this process's memory, then the disk), or None."""
    if not enabled():
        return None
    hit = _memory.get(k)
    if hit is not None:
        _memory.move_to_end(k)
        return hit
    if not on_disk():
        return None
    try:
        with open(cache_dir() / f"{k}.pkl", "rb") as fh:
            obj = pickle.load(fh)
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError, ValueError):
        return None
    _remember(k, obj)
    return obj


def vehicle(vehicle_params):
    """The :class:`.model.Vehicle` of ``vehicle_params``: a cached plant's (the plant's own
    arrays, bit for bit: a scene drawing a run's vehicle starts in milliseconds instead of
    solving the modes again), else a new one."""
    sc = load(key(vehicle_params))
    v = getattr(sc, "vehicle", None)
    if v is None:
        from .model import Vehicle
        v = Vehicle(vehicle_params)
    return v


def remember(k: str, obj) -> None:
    """Keep ``obj`` in this process's memory only (when caching is on)."""
    if enabled():
        _remember(k, obj)


def _remember(k: str, obj) -> None:
    _memory[k] = obj
    _memory.move_to_end(k)
    while len(_memory) > IN_MEMORY:
        _memory.popitem(last=False)


def save(k: str, obj) -> None:
    if not enabled():
        return
    _remember(k, obj)
    if not on_disk():
        return
    d = cache_dir()
    try:
        d.mkdir(mode=0o700, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=d, suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            pickle.dump(obj, fh, protocol=4)
        os.replace(tmp, d / f"{k}.pkl")
        files = sorted(d.glob("*.pkl"), key=lambda f: f.stat().st_mtime)
        for f in files[:-KEEP]:     # the most recent KEEP models (about 0.5 MB each)
            f.unlink(missing_ok=True)
    except OSError:
        pass                        # a cache that cannot be written is only slower
