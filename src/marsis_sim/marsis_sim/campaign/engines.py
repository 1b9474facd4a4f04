"""Where the batches of a campaign run: ``local`` (threads of this process, each driving a
case process of its own: no set-up) or ``dask`` (a ``distributed.LocalCluster`` by default,
any running scheduler with ``--scheduler``). Both run :func:`.runner.run_batch`, so a row
does not depend on the engine, the number of workers or the order batches finish in.

Dask's own rules apply to its tasks: a task is submitted with a unique key (``pure=False``),
so identical batches are never merged; a worker that dies has its tasks re-run on another
(Dask retries a task whose worker died, up to ``distributed.scheduler.allowed-failures``);
a task that killed workers that many times comes back as ``KilledWorker``, and its cases are
rows "crashed" with that reason. The coordinator keeps the first result of a batch and
ignores a repeat, so nothing is counted twice.
"""
from __future__ import annotations

import concurrent.futures as cf
import signal
import threading
import uuid
from dataclasses import dataclass

from .runner import failed_row, run_batch

ENGINES = ("local", "dask")
#: how often the coordinator's wait for a batch wakes [s]: a Ctrl-C that a library's thread caught
#: (pyarrow's, Dask's) is handled by the main thread only when it runs, so it never sleeps longer
TICK_S = 0.2


@dataclass
class Batch:
    index: int
    cases: list[int]
    draws: list | None = None          # a worst-case search's points (else the spec's draws)


class LocalEngine:
    """``workers`` threads, each with its own case process (which dies with its thread:
    :mod:`.runner`)."""

    def __init__(self, workers: int):
        self.workers = workers
        self.pool = cf.ThreadPoolExecutor(max_workers=workers, thread_name_prefix="marsis-case",
                                          initializer=hold_stop_signals)

    def prestart(self, spec_ref) -> None:
        """Every thread's case process started now, each by its thread (so that it dies with
        it), before the first batch: a task per thread, held at a barrier until all have one."""
        from .runner import prestart
        gate = threading.Barrier(self.workers)

        def start():
            try:
                gate.wait(timeout=10.0)
            except threading.BrokenBarrierError:
                pass
            try:
                prestart(spec_ref)
            except Exception:                  # (its first batch starts it again, and says why)
                pass
        for _ in range(self.workers):
            self.pool.submit(start)

    def submit(self, spec_ref, batch: Batch, timeout_s: float):
        return self.pool.submit(run_batch, spec_ref, batch.cases, timeout_s, batch.draws)

    def as_completed(self, futures, tick_s: float = TICK_S):
        """Each future as it finishes, the waiting woken every ``tick_s`` (see :data:`TICK_S`)."""
        pending = set(futures)
        while pending:
            done, pending = cf.wait(pending, timeout=tick_s, return_when=cf.FIRST_COMPLETED)
            yield from done

    def result(self, fut, batch: Batch) -> list[dict]:
        return fut.result()

    def close(self, cancel: bool = False) -> None:
        self.pool.shutdown(wait=True, cancel_futures=cancel)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close(cancel=exc[0] is not None)


class EngineLost(Exception):
    """The engine stopped answering mid-run (a Dask scheduler killed or unreachable)."""


#: how long a client waits for a scheduler given by address to answer [s] (--connect-timeout)
CONNECT_TIMEOUT_S = 10.0


class DaskEngine:
    """A Dask client: of a new LocalCluster of ``workers`` one-thread workers, or of the
    scheduler at ``address`` (which must answer within ``connect_timeout_s``)."""

    def __init__(self, workers: int, address: str | None = None, connect_timeout_s: float = CONNECT_TIMEOUT_S):
        import distributed
        self.distributed = distributed
        self.address = address
        if address:
            from ..errors import ParameterError
            self.cluster = None
            try:
                self.client = distributed.Client(address, set_as_default=False, timeout=connect_timeout_s)
            except (OSError, TimeoutError, ValueError, TypeError) as exc:
                why = str(exc).split("\n")[0] or type(exc).__name__
                raise ParameterError(f"--scheduler {address}: no Dask scheduler answered within "
                                     f"{connect_timeout_s:g} s ({why}); start one (dask scheduler), or give "
                                     f"--connect-timeout more time") from None
        else:
            import dask
            # workers that may start processes: each runs its cases in a case process of its
            # own (a case that crashes or hangs is then one row, not a lost worker)
            dask.config.set({"distributed.worker.daemon": False,
                             # the workers' own sampling (a stack profiler every 10 ms, a GIL
                             # monitor every 1 ms, the event loop's tick every 20 ms) took some
                             # 10 % of the cases' CPU on two cores: off, or slower
                             "distributed.worker.profile.enabled": False,
                             "distributed.admin.system-monitor.gil.enabled": False,
                             "distributed.admin.tick.interval": "500ms"})
            self.cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                                    dashboard_address=None, silence_logs=40)
            self.client = distributed.Client(self.cluster, set_as_default=False)
        self.workers = workers

    def prestart(self, spec_ref) -> None:
        """Every worker's case process started now, by a task on that worker (as the local
        engine's threads do: :meth:`LocalEngine.prestart`); the futures are kept, since Dask
        drops a task whose future is gone."""
        from .runner import prestart
        workers = list(self.client.scheduler_info().get("workers", {}))
        self._warming = [self.client.submit(prestart, spec_ref, workers=[w], allow_other_workers=False, pure=False,
                                            key=f"marsis-start-{uuid.uuid4().hex[:8]}") for w in workers]

    def submit(self, spec_ref, batch: Batch, timeout_s: float):
        return self.client.submit(run_batch, spec_ref, batch.cases, timeout_s, batch.draws, pure=False,
                                  key=f"marsis-batch-{batch.index}-{uuid.uuid4().hex[:8]}")

    def as_completed(self, futures, tick_s: float = TICK_S):
        """Each future as it finishes, polled every ``tick_s`` (see :data:`TICK_S`)."""
        import time
        ac = self.distributed.as_completed(futures, loop=self.client.loop)
        while not ac.is_empty():
            ready = ac.next_batch(block=False)
            if ready:
                yield from ready
            else:
                time.sleep(tick_s)

    def result(self, fut, batch: Batch) -> list[dict]:
        try:
            return fut.result()
        except self.distributed.KilledWorker as exc:
            return [failed_row(c, "crashed", f"its worker died while running it, and again on retry "
                                             f"({type(exc).__name__})", {}, 0.0) for c in batch.cases]
        except (self.distributed.comm.CommClosedError, OSError, TimeoutError,
                self.distributed.client.FutureCancelledError) as exc:
            raise EngineLost(f"the Dask scheduler{' at ' + self.address if self.address else ''} stopped "
                             f"answering ({type(exc).__name__})") from None

    def close(self, cancel: bool = False) -> None:
        import contextlib
        import logging
        # a scheduler already gone: the client's close says so in tracebacks on its logger
        for name in ("distributed", "distributed.client", "distributed.comm", "tornado"):
            logging.getLogger(name).setLevel(logging.CRITICAL)
        try:
            with contextlib.suppress(Exception):
                self.client.close(timeout=5)
        finally:
            if self.cluster is not None:
                self.cluster.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close(cancel=exc[0] is not None)


STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def hold_stop_signals() -> None:
    """Block Ctrl-C and SIGTERM in the calling thread (an engine's): a signal sent to the
    process then reaches the main thread, whose wait it interrupts at once (a thread that
    caught it instead left the main thread asleep until the next batch finished, or past the
    last: a Ctrl-C after the first batch was seen a batch late, or not at all)."""
    signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)


def engine(name: str, workers: int, scheduler: str | None = None, connect_timeout_s: float = CONNECT_TIMEOUT_S):
    """The engine ``name``; every thread it starts now (Dask's event loop, say) inherits the
    stop signals blocked (:func:`hold_stop_signals`), the calling thread keeps its mask."""
    held = signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
    try:
        if name == "dask":
            return DaskEngine(workers, scheduler, connect_timeout_s)
        return LocalEngine(workers)
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, held)
