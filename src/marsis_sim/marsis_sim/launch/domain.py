"""The run's ``ROS_DOMAIN_ID``: a free one, held by a lock file for the whole run, so that runs
on one machine never share a domain."""
from __future__ import annotations

import fcntl
import os
import tempfile
from pathlib import Path

from ..params import ParameterError

from ..scenario.model import DOMAIN_IDS  # noqa: F401  (the range ROS 2 recommends on Linux)


class DomainLock:
    """A held ``ROS_DOMAIN_ID``: an exclusive ``flock`` on ``marsis_ros_domain_<id>.lock`` in
    the system temp directory. The kernel drops the lock when its process dies, so a dead
    run's id is free again at once; :meth:`close` removes the file (while still holding it)."""

    def __init__(self, domain_id: int, path: Path, fh):
        self.domain_id, self.path, self._fh = domain_id, path, fh

    def describe(self, info: dict) -> None:
        """What holds this id, for ``marsis tc`` to find the run: JSON in the lock file."""
        import json
        if self._fh is None:
            return
        self._fh.seek(0)
        self._fh.truncate()
        self._fh.write(json.dumps({"domain_id": self.domain_id, "pid": os.getpid(), **info}))
        self._fh.flush()

    def close(self) -> None:
        if self._fh is None:
            return
        try:
            self.path.unlink(missing_ok=True)
        finally:
            self._fh.close()
            self._fh = None


def _try_lock(path: Path):
    """The locked file, or None when another process holds it. A file unlinked by its
    holder between our open and our lock is not the current one: try again on the new one."""
    while True:
        fh = open(path, "a")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.close()
            return None
        try:
            same = os.stat(path).st_ino == os.fstat(fh.fileno()).st_ino
        except FileNotFoundError:
            same = False
        if same:
            return fh
        fh.close()


def acquire_domain_id(preferred: int | None = None):
    """``(id, DomainLock)``: the ``preferred`` id if free (ParameterError when out of range or
    held by another run), else a free one in 1..100."""
    lock_dir = Path(tempfile.gettempdir())
    lo, hi = DOMAIN_IDS
    if preferred is not None and not (isinstance(preferred, int) and lo <= preferred <= hi):
        raise ParameterError(f"domain id {preferred!r}: allowed {lo}..{hi} (ROS_DOMAIN_ID)")
    ids = [preferred] if preferred is not None else list(range(1, 101))
    start = os.getpid() % len(ids)
    for i in ids[start:] + ids[:start]:
        path = lock_dir / f"marsis_ros_domain_{i}.lock"
        fh = _try_lock(path)
        if fh is not None:
            return i, DomainLock(i, path, fh)
    if preferred is not None:
        raise ParameterError(f"domain id {preferred}: held by another marsis run now "
                             f"({lock_dir / f'marsis_ros_domain_{preferred}.lock'}); choose another "
                             f"or leave it unset for a free one")
    raise ParameterError("no free ROS_DOMAIN_ID in 1..100: another marsis run holds each")


def live_runs() -> list[dict]:
    """The runs of this machine now: each held lock's description (its ``domain_id``,
    ``pid``, ``scenario``, ``bag``, ``mode``), by domain id. A lock no process holds is a
    run that ended (or died): left out."""
    import json
    out = []
    lock_dir = Path(tempfile.gettempdir())
    for path in sorted(lock_dir.glob("marsis_ros_domain_*.lock")):
        try:
            fh = open(path)
        except OSError:
            continue
        with fh:
            try:
                fcntl.flock(fh, fcntl.LOCK_SH | fcntl.LOCK_NB)
            except OSError:                     # held: a live run
                try:
                    out.append(json.loads(path.read_text() or "{}"))
                except (OSError, ValueError):
                    out.append({"domain_id": int(path.stem.rsplit("_", 1)[1])})
                continue
            fcntl.flock(fh, fcntl.LOCK_UN)
    return sorted(out, key=lambda d: d.get("domain_id", 0))
