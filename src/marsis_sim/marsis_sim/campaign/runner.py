"""Running the cases of a batch, each case isolated: the in-process tier steps a batch's
cases together (:func:`.inprocess.run_batch`), and when the batch raises, outlasts its time
or kills its process, each of its cases runs again alone, so that only the case at fault is
a row: "error" (with its exception), "timeout" (stopped in the loop, or its process killed
when it does not come back) or "crashed" (its process died); the batch goes on with a new
process. No ROS imports here (the ROS tier's case starts its nodes as processes of its own).

The cases run in a child process (``multiprocessing``, spawn) that lives as long as the
thread that drives it: it keeps the models it built (boom modes, vehicle matrices) between
cases, and a batch costs no new interpreter. Both engines drive the same :func:`run_batch`:
``local`` from threads of the coordinator, ``dask`` from the workers' task threads.
"""
from __future__ import annotations

import os
import threading
import time
import traceback
import weakref

#: seconds a case's process may overrun its case_timeout_s before it is killed, at most (its
#: own deadline check stops a slow loop at the next step, ms after; the grace is for the row's
#: analysis and delivery): half the timeout, between 1 s and this
KILL_GRACE_S = 5.0


def kill_grace_s(timeout_s: float) -> float:
    """How long past ``timeout_s`` [s] a case's process is given before it is killed [s]."""
    return min(KILL_GRACE_S, max(1.0, 0.5 * timeout_s))
_local = threading.local()
_all: weakref.WeakSet = weakref.WeakSet()     # every case process of this process (to stop at Ctrl-C)
_stopping = threading.Event()


def load_spec(spec_path: str, cases: int | None, digest: str, results_dir: str | None = None):
    """The campaign's spec in a worker, refused when it is not the one the campaign began with."""
    from .spec import CampaignSpec
    spec = CampaignSpec.load(spec_path, cases, preflight=False)     # (its coordinator checked it)
    if spec.digest() != digest:
        raise RuntimeError("the campaign's spec or its files changed while it ran")
    spec.results_dir = results_dir
    return spec


def _child(conn, spec_path: str, cases: int | None, digest: str, results_dir: str | None = None) -> None:
    """The case process: reads case ids, answers rows, until told to stop."""
    try:
        import ctypes
        import signal
        ctypes.CDLL(None).prctl(1, int(signal.SIGKILL))         # die with the thread that drives it
    except (OSError, AttributeError):
        pass
    os.environ.setdefault("MARSIS_CACHE", "memory")             # models are kept in memory here
    from .case import base_scenario
    try:
        spec = load_spec(spec_path, cases, digest, results_dir)
    except RuntimeError as exc:
        conn.send(("fatal", str(exc)))
        return
    base = base_scenario(spec)
    factories: dict = {}
    _warm_up(spec, base)
    while True:
        try:
            msg = conn.recv()
        except EOFError:
            return
        if msg is None:
            return
        ids, draws = msg
        conn.send(("started", ids))
        for row in _run_cases(spec, base, ids, draws, factories):
            conn.send(("row", row))


def _warm_up(spec, base) -> None:
    """Before the first batch (which may not have come yet: the coordinator is still checking
    the spec), what every in-process case needs first: the stepping's and the analysis' modules,
    and the models a case shares (the booms' springless planes), by preparing case 0 once.
    Nothing of it is kept but what the cases would build the same; a failure here is the first
    batch's to report."""
    if spec.tier != "inprocess":
        return
    import importlib
    try:
        from .case import build
        from .inprocess import prepare
        prepare(spec, build(spec, 0, base))
        # the stepping, the analysis, its fits (scipy.optimize) and its bounds (scipy.stats)
        for name in ("marsis_sim.simulate", "marsis_sim.analysis.run_metrics", "scipy.optimize", "scipy.stats"):
            importlib.import_module(name)
    except Exception:
        pass


def _run_cases(spec, base, ids: list[int], draws: list | None, factories: dict) -> list[dict]:
    """The rows of ``ids``: stepped together when they can be (the in-process tier), each
    alone when the batch raises or outlasts its time (so the case at fault is found)."""
    from .case import build
    rows: dict[int, dict] = {}
    prepared = []
    t0 = time.perf_counter()
    for i, c in enumerate(ids):
        d = None if draws is None else draws[i]
        try:
            case = build(spec, c, base, d)
            prepared.append(_prepare(spec, case))
        except Exception as exc:                     # a case that cannot even be built
            rows[c] = failed_row(c, "error", f"{type(exc).__name__}: {exc}", d or spec.draws(c),
                                 time.perf_counter() - t0, traceback.format_exc(limit=6))
    if spec.tier == "ros":
        for p in prepared:
            rows[p.case.id] = _isolated(spec, [p], factories)[0]
    else:
        from .inprocess import run_batch
        groups: dict[tuple, list] = {}
        for p in prepared:
            groups.setdefault(p.layout, []).append(p)
        for group in groups.values():
            try:
                done = run_batch(spec, group, time.monotonic() + spec.case_timeout_s * max(1.0, len(group) / 4),
                                 factories)
            except Exception:                        # find the case at fault: each alone
                done = [_isolated(spec, [p], factories)[0] for p in (_prepare(spec, p.case) for p in group)]
            for r in done:
                rows[r["case"]] = r
    return [rows[c] for c in ids]


def _prepare(spec, case):
    if spec.tier == "ros":
        return _RosCase(case)
    from .inprocess import prepare
    return prepare(spec, case)


class _RosCase:
    def __init__(self, case):
        self.case = case


def _isolated(spec, cases: list, factories: dict) -> list[dict]:
    """One case alone, with its own time limit; a failure is its row."""
    (p,) = cases
    t0 = time.perf_counter()
    try:
        if spec.tier == "ros":
            from .ros_tier import run_case
            return [run_case(spec, p.case, time.monotonic() + spec.case_timeout_s, factories)]
        from .inprocess import run_batch
        return run_batch(spec, [p], time.monotonic() + spec.case_timeout_s, factories)
    except Exception as exc:
        from .inprocess import CaseTimeout
        status = "timeout" if isinstance(exc, CaseTimeout) else "error"
        return [failed_row(p.case.id, status, str(exc) if status == "timeout" else f"{type(exc).__name__}: {exc}",
                           p.case.draws, time.perf_counter() - t0,
                           traceback.format_exc(limit=6) if status == "error" else "")]


def failed_row(case_id: int, status: str, reason: str, draws: dict, wall_s: float, trace: str = "") -> dict:
    row = {"case": case_id, "status": status, "reason": reason, "passed": False, "wall_s": wall_s, "trace": trace}
    row.update({f"draw.{k}": v for k, v in draws.items()})
    return row


class CaseProcess:
    """One child process running cases for the thread that owns it."""

    def __init__(self, spec_path: str, cases: int | None, digest: str, results_dir: str | None = None):
        import multiprocessing as mp
        self.args = (spec_path, cases, digest, results_dir)
        self.ctx = mp.get_context("spawn")
        self.proc = None
        self.conn = None

    def start(self) -> None:
        if _stopping.is_set():
            raise RuntimeError("the campaign is stopping")
        _all.add(self)
        import signal
        self.conn, child = self.ctx.Pipe()
        self.proc = self.ctx.Process(target=_child, args=(child, *self.args), daemon=True)
        # the case process inherits Ctrl-C and SIGTERM blocked: the coordinator alone decides
        # (it kills its case processes when stopped), and no case prints a KeyboardInterrupt.
        # multiprocessing's resource tracker is started first: starting it inside the blocked
        # span would UNBLOCK both signals on its way out (resource_tracker.ensure_running)
        from multiprocessing import resource_tracker
        resource_tracker.ensure_running()
        held = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
        try:
            with _main_script_hidden():
                self.proc.start()
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, held)
        child.close()

    def stop(self) -> None:
        if self.proc is not None:
            try:
                self.conn.send(None)
            except (OSError, BrokenPipeError):
                pass
            self.proc.join(2.0)
            if self.proc.is_alive():
                self.proc.kill()
                self.proc.join()
        self.proc = None

    def kill(self) -> None:
        if self.proc is not None:
            self.proc.kill()
            self.proc.join()
            self.proc = None

    def run(self, ids: list[int], draws: list | None, timeout_s: float) -> list[dict]:
        """The rows of ``ids``, stepped together in the case process; when the process
        outlasts the batch's time or dies, each case again alone, so that only the case at
        fault is a row "timeout" or "crashed"."""
        got = self._run(ids, draws, timeout_s * max(1.0, len(ids) / 4))
        if len(got) == len(ids):
            return got
        done = {r["case"]: r for r in got}
        for i, c in enumerate(ids):
            if c not in done:
                (done[c],) = self._run([c], None if draws is None else [draws[i]], timeout_s, alone=True)
        return [done[c] for c in ids]

    def _run(self, ids: list[int], draws: list | None, timeout_s: float, alone: bool = False) -> list[dict]:
        if self.proc is None or not self.proc.is_alive():
            self.start()
        t0 = time.perf_counter()
        rows: list[dict] = []
        try:
            self.conn.send((ids, draws))
            deadline = None
            while len(rows) < len(ids):
                wait = 3600.0 if deadline is None else max(deadline - time.monotonic(), 0.0)
                if not self.conn.poll(wait):
                    self.kill()
                    if not alone:
                        return rows
                    return [failed_row(ids[0], "timeout", f"the case took longer than case_timeout_s = "
                                       f"{timeout_s:g} s and did not stop (its process was killed)",
                                       (draws or [{}])[0] or {}, time.perf_counter() - t0)]
                kind, payload = self.conn.recv()
                if kind == "started":
                    deadline = time.monotonic() + timeout_s + kill_grace_s(timeout_s)
                elif kind == "row":
                    rows.append(payload)
                elif kind == "fatal":
                    raise RuntimeError(payload)
            return rows
        except (EOFError, OSError, BrokenPipeError):
            code = self.proc.exitcode if self.proc is not None else None
            self.kill()
            if not alone:
                return rows
            how = f"was killed by signal {-code}" if code is not None and code < 0 else f"exited ({code})"
            return [failed_row(ids[0], "crashed", f"the case's process {how}", (draws or [{}])[0] or {},
                               time.perf_counter() - t0)]


class _main_script_hidden:
    """While a case process starts, the user's script that called the campaign is not the
    ``__main__`` multiprocessing's spawn re-runs in the child (it would run its campaign again:
    a script without an ``if __name__ == "__main__":`` guard is what a user writes). The child
    needs nothing of it: its target is this module's."""

    def __enter__(self):
        import sys
        self.main = sys.modules.get("__main__")
        self.saved = {}
        for k in ("__file__", "__spec__"):
            if self.main is not None and k in vars(self.main):
                self.saved[k] = vars(self.main)[k]
        if self.main is not None:
            vars(self.main).pop("__file__", None)
            self.main.__spec__ = None
        return self

    def __exit__(self, *exc):
        if self.main is not None:
            vars(self.main).update(self.saved)
            if "__spec__" not in self.saved:
                self.main.__spec__ = None


def _process_for(spec_ref: tuple) -> CaseProcess:
    """This thread's case process for the campaign ``spec_ref`` (one at a time)."""
    cur = getattr(_local, "proc", None)
    if cur is None or cur.args != spec_ref:
        if cur is not None:
            cur.stop()
        cur = _local.proc = CaseProcess(*spec_ref)
    return cur


def prestart(spec_ref: tuple) -> None:
    """Start this thread's case process for ``spec_ref`` now, without waiting for it (an
    engine's thread, ahead of its first batch: the interpreter's start and imports, a second or
    so, then run beside the coordinator's own checks of the spec). In a daemonic process (see
    :func:`run_batch`) the cases run in the thread: its spec and base scenario are loaded."""
    import multiprocessing as mp
    if mp.current_process().daemon:
        _in_thread(spec_ref)
        return
    p = _process_for(spec_ref)
    if p.proc is None:
        p.start()


def run_batch(spec_ref: tuple, case_ids: list[int], timeout_s: float, draws: list | None = None) -> list[dict]:
    """The rows of ``case_ids`` (in order), each case isolated. ``spec_ref``: (spec path, cases
    override, digest, results directory); ``draws``: the points of a worst-case search, else the spec's own.
    In a daemonic process (a Dask worker started so), which may have no children, the cases
    run in this thread: a case that raises or outlasts its time is still its own row, one that
    kills the process is Dask's to retry."""
    import multiprocessing as mp
    if mp.current_process().daemon:
        return _in_thread(spec_ref).run(list(case_ids), draws)
    return _process_for(spec_ref).run(list(case_ids), draws, timeout_s)


class _InThread:
    """The case process's work, done in the calling thread (see :func:`run_batch`)."""

    def __init__(self, spec_ref: tuple):
        from .case import base_scenario
        self.spec = load_spec(*spec_ref)
        self.base, self.factories, self.ref = base_scenario(self.spec), {}, spec_ref

    def run(self, ids: list[int], draws: list | None) -> list[dict]:
        return _run_cases(self.spec, self.base, ids, draws, self.factories)


def _in_thread(spec_ref: tuple) -> _InThread:
    cur = getattr(_local, "inline", None)
    if cur is None or cur.ref != spec_ref:
        cur = _local.inline = _InThread(spec_ref)
    return cur


def close_thread_process() -> None:
    cur = getattr(_local, "proc", None)
    if cur is not None:
        cur.stop()
        _local.proc = None


def kill_all(stopping: bool = True) -> None:
    """Kill every case process of this process now: the coordinator was interrupted (and no
    new one starts: ``stopping``), or its campaign was refused before its first batch."""
    if stopping:
        _stopping.set()
    for p in list(_all):
        try:
            p.kill()
        except Exception:
            pass
