"""``marsis campaign run``: the cases of a spec, in batches, on an engine, into a results
directory, with progress, interruption and resume (no ROS imports)."""
from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from . import store
from .engines import CONNECT_TIMEOUT_S, Batch, EngineLost, engine
from .spec import CampaignSpec


@dataclass
class CampaignResult:
    out_dir: Path
    cases: int               # cases in the campaign
    ran: int                 # cases this call ran
    failed: int              # of those, not "ok" (raised, timed out, crashed)
    passed: int              # of those, every requirement met
    wall_s: float
    interrupted: int = 0     # 128 + the signal, when stopped
    lost: str = ""           # why the engine stopped answering mid-run ('' when it did not)


class Progress:
    """``cases done/total, failures, rate, ETA``: one live line on a terminal, a plain line
    every few seconds otherwise."""

    def __init__(self, total: int, quiet: bool = False, every_s: float = 5.0):
        self.total, self.quiet, self.every_s = total, quiet, every_s
        self.t0 = self.last = time.monotonic()
        self.tty = sys.stdout.isatty()

    def show(self, done: int, failed: int, not_passed: int, final: bool = False) -> None:
        if self.quiet:
            return
        now = time.monotonic()
        if not final and not self.tty and now - self.last < self.every_s:
            return
        self.last = now
        rate = done / max(now - self.t0, 1e-9)
        eta = (self.total - done) / rate if rate > 0 else float("inf")
        text = (f"[campaign] {done}/{self.total} cases, {failed} failed to run, {not_passed} not passing, "
                f"{rate:.3g} cases/s, ETA {eta:.0f} s")
        if final and not self.tty and (done, failed, not_passed) == getattr(self, "_shown", None):
            return                                   # (the last batch's line said it)
        self._shown = (done, failed, not_passed)
        if self.tty:
            print("\r" + text.ljust(96), end="\n" if final else "", flush=True)
        else:
            print(text, flush=True)


def plan_batches(todo: list[int], batch_cases: int, first_index: int = 0, workers: int = 1) -> list[Batch]:
    """The cases ``todo`` as batches of at most ``batch_cases``, in order: as many as that needs,
    rounded up to a multiple of ``workers``, the cases shared evenly between them (sizes differ
    by one at most). Every worker then has the same work: with 1109 cases in batches of 64 on
    two workers, 17 full batches and one of 21 left one worker a whole batch (some 4 s) alone
    at the end. A case's row does not depend on its batch."""
    if not todo:
        return []
    n = -(-len(todo) // max(batch_cases, 1))
    n = min(-(-n // max(workers, 1)) * max(workers, 1), len(todo))
    size, extra = divmod(len(todo), n)
    out, j = [], 0
    for i in range(n):
        k = size + (i < extra)
        out.append(Batch(first_index + i, todo[j:j + k]))
        j += k
    return out


def run_campaign(spec: CampaignSpec, out_dir: str | Path, engine_name: str = "local", workers: int | None = None,
                 scheduler: str | None = None, resume: bool = False, quiet: bool = False,
                 connect_timeout_s: float = CONNECT_TIMEOUT_S, check_spec: bool = False) -> CampaignResult:
    """Run every case of ``spec`` not yet in ``out_dir``; interrupted (Ctrl-C, SIGTERM), it
    keeps every finished batch and returns ``interrupted`` = 128 + the signal; an engine that
    stops answering (a Dask scheduler killed) keeps them too and returns ``lost``. Nothing is
    written before the engine answers (a scheduler address that does not: ParameterError).
    ``check_spec``: ``spec`` was loaded without its pre-flight (``CampaignSpec.load(...,
    preflight=False)``): it runs here, while the engine's case processes start."""
    import signal
    out = Path(out_dir).resolve()
    total = spec.total_cases
    store.check_out(out, resume)
    workers = workers or max(os.cpu_count() or 1, 1)
    # one BLAS thread in every case process, as in every node (the plant's matrices are small,
    # and a case's numbers then do not depend on how a library split its sums): set before the
    # engine starts its workers, which inherit it
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")
    eng = engine(engine_name, workers, scheduler, connect_timeout_s)
    spec_ref = spec.ref(out)
    try:
        if check_spec:
            eng.prestart(spec_ref)
            from .case import preflight
            preflight(spec)
        done = store.begin(out, spec, total, resume)
    except BaseException:
        eng.close()
        if check_spec:
            from .runner import kill_all
            kill_all(stopping=False)          # the case processes started for it
        raise
    todo = [c for c in range(total) if c not in done]
    first = 1 + max((int(f.stem.split("_")[1]) for f in (out / store.RESULTS).glob("batch_*.parquet")), default=-1)
    batches = plan_batches(todo, spec.batch_cases, first, workers)
    progress = Progress(len(todo), quiet)
    t0 = time.monotonic()
    ran = failed = passed = 0
    stop = {"sig": 0, "writing": False}

    def on_signal(signum, _frame):
        stop["sig"] = signum
        if not stop["writing"]:          # a batch's file and its record are written to their end
            raise KeyboardInterrupt
    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    lost = ""
    try:
        pending = {eng.submit(spec_ref, b, spec.case_timeout_s): b for b in batches}
        written: set[int] = set()
        for fut in eng.as_completed(list(pending)):
            b = pending[fut]
            rows = eng.result(fut, b)
            if b.index in written:             # a batch Dask ran twice: counted once
                continue
            written.add(b.index)
            stop["writing"] = True
            try:
                store.write_batch(out, b.index, rows)
            finally:
                stop["writing"] = False
            if stop["sig"]:
                raise KeyboardInterrupt
            ran += len(rows)
            failed += sum(1 for r in rows if r["status"] != "ok")
            passed += sum(1 for r in rows if r.get("passed"))
            progress.show(ran, failed, ran - passed)
    except KeyboardInterrupt:
        stop["sig"] = stop["sig"] or signal.SIGINT
    except EngineLost as exc:
        lost = str(exc)
    finally:
        signal.signal(signal.SIGINT, signal.SIG_IGN)        # the shutdown runs to its end
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        try:
            if stop["sig"]:
                from .runner import kill_all
                kill_all()
            eng.close(cancel=bool(stop["sig"] or lost))
        finally:
            for s, h in previous.items():
                signal.signal(s, h)
    progress.show(ran, failed, ran - passed, final=True)
    return CampaignResult(out, total, ran, failed, passed, time.monotonic() - t0,
                          128 + stop["sig"] if stop["sig"] else 0, lost)
