"""A disk cache of the flexible vehicle's equations of motion (its modes, hybrid matrices and
the exponential integrator's stage matrices), so that a run's start does not redo ~0.4 s of
eigen-solutions and matrix exponentials it did before (issue #7, the fixed cost of a run).

The key is the SHA-256 of the pickled ``VehicleParams`` (every number the model is built
from) and of the source of every module of ``marsis_sim.physics``: a change of parameters or
of the physics code is a new key. Files live in ``<system temp>/marsis_cache_<uid>/``, are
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


def key(vehicle_params) -> str:
    h = hashlib.sha256(pickle.dumps(vehicle_params, protocol=4))
    h.update(_source_hash().encode())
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
