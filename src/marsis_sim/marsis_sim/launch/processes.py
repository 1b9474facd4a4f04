"""Starting, supervising and stopping the node processes of a run (and the launcher's own
signal handling)."""
from __future__ import annotations

import ctypes
import os
import re
import signal
import subprocess
import time
import sys
from pathlib import Path

from .. import yamlio
from ..nodes import NODE_STOP_SIGNALS

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


class _Interrupted(Exception):
    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


_caught: list[int] = []           # the stop signals this run's handler has seen


def _raise_interrupted(signum, _frame):
    """The launcher's stop handler: raises :class:`_Interrupted` and remembers the signal, so
    that one whose exception a callback swallowed is still seen at the next safe point
    (:func:`_check_interrupted`): a signal that lands while ``subprocess`` forks a node runs
    this inside os.fork's at-fork hooks, which print an exception as 'Exception ignored' and
    go on (a fresh-clone run lost a Ctrl-C there and ran to the end with exit 0)."""
    _caught.append(signum)
    raise _Interrupted(signum)


def _check_interrupted() -> None:
    """Raise :class:`_Interrupted` for a stop signal seen since the handler was installed."""
    if _caught:
        raise _Interrupted(_caught[0])


def _set_stop_handlers(handler) -> dict:
    """Install ``handler`` for SIGINT, SIGTERM and SIGHUP, whatever was inherited (a script's
    background job starts with SIGINT ignored); returns the previous handlers. Only the main
    thread can set handlers; elsewhere nothing changes."""
    import threading
    if threading.current_thread() is not threading.main_thread():
        return {}
    if handler is _raise_interrupted:
        _caught.clear()
    return {s: signal.signal(s, handler) for s in STOP_SIGNALS}


def _start(cmd: list[str], log_name: str, launch_dir: Path, logs: dict, env: dict,
           hold_signals: bool = False) -> subprocess.Popen:
    logs[log_name] = open(launch_dir / f"{log_name}.log", "wb")
    return subprocess.Popen(cmd, env=env, stdout=logs[log_name], stderr=subprocess.STDOUT,
                            stdin=subprocess.DEVNULL, start_new_session=True,
                            preexec_fn=_die_with_launcher(os.getpid(), hold_signals))


def node_environment(domain_id: int | None = None) -> dict:
    """The environment of a run's nodes: this one, discovery kept on this machine, unbuffered
    output, one BLAS thread per node unless the user says otherwise (the nodes' linear algebra
    is tiny, and five thread pools starting at once on two cores slow the start-up), and
    ``ROS_DOMAIN_ID`` when given."""
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE=os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST"),
               PYTHONUNBUFFERED="1",
               _ROS_WHEELS_BOOTSTRAP_COMPLETE=os.environ.get("_ROS_WHEELS_BOOTSTRAP_COMPLETE", "1"),
               OPENBLAS_NUM_THREADS=os.environ.get("OPENBLAS_NUM_THREADS", "1"))
    if domain_id is not None:
        env["ROS_DOMAIN_ID"] = str(domain_id)
    return env


class ForkServer:
    """The launcher's side of :mod:`.forkserver`. It starts preloading at once (``marsis
    launch`` starts it first, beside its own checks); :meth:`start` forks a node from it, in
    the run's environment, and returns a :class:`ForkedProcess`."""

    SCRIPT = Path(__file__).with_name("forkserver.py")

    def __init__(self, env: dict | None = None):
        import queue
        import tempfile
        import threading
        self._err = tempfile.TemporaryFile()       # the server's own output (a failed import, say)
        self.p = subprocess.Popen([sys.executable, "-P", str(self.SCRIPT)], env=env or node_environment(),
                                  stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self._err,
                                  start_new_session=True, preexec_fn=_die_with_launcher(os.getpid()))
        self.codes: dict[int, int] = {}
        self.cpu_s: dict[int, float] = {}          # pid -> CPU time [s] of an ended node
        self.gone = False                         # the server's output ended
        self.cond = threading.Condition()
        self.replies: queue.Queue = queue.Queue()
        threading.Thread(target=self._read, name="forkserver-reader", daemon=True).start()

    def _read(self) -> None:
        import json
        for line in self.p.stdout:
            msg = json.loads(line)
            if "exit" in msg:
                with self.cond:
                    self.codes[msg["exit"]] = msg["code"]
                    self.cpu_s[msg["exit"]] = msg["cpu_s"]
                    self.cond.notify_all()
            else:
                self.replies.put(msg)
        with self.cond:
            self.gone = True
            self.cond.notify_all()
        self.replies.put({"error": "the node fork server ended"})

    def said(self) -> str:
        """What the server itself wrote (nothing, unless it failed)."""
        self._err.seek(0)
        return self._err.read().decode(errors="replace")

    def start(self, cmd: list[str], log: Path, hold_signals: bool, env: dict) -> "ForkedProcess":
        """Fork ``cmd`` (``[python, -m, module, *args]``) in ``env``, its output in ``log``."""
        import json
        import queue
        try:
            self.p.stdin.write((json.dumps({"module": cmd[2], "args": cmd[3:], "log": str(log), "env": env,
                                            "hold": hold_signals, "title": " ".join(cmd)}) + "\n").encode())
            self.p.stdin.flush()
            reply = self.replies.get(timeout=60.0)
        except (OSError, queue.Empty):
            reply = {"error": "the node fork server does not answer"}
        if "error" in reply:             # (with a pid: the child ended before its start was made)
            last = self.said().strip().splitlines()[-1:]
            raise RuntimeError(f"cannot start {cmd[2]}: {reply['error']}" + (f": {last[0]}" if last else ""))
        return ForkedProcess(self, reply["pid"], cmd)

    def close(self, launch_dir: Path | None = None) -> None:
        """End the server (its nodes have ended: a live one gets its parent-death SIGINT);
        what it said, if anything, into ``launch_dir/forkserver.log``."""
        try:
            self.p.stdin.close()
        except OSError:
            pass
        try:
            self.p.wait(timeout=5.0)
        except subprocess.TimeoutExpired:
            self.p.kill()
            self.p.wait()
        said = self.said()
        if said and launch_dir is not None:
            try:
                (launch_dir / "forkserver.log").write_text(said)
            except OSError:
                pass
        self._err.close()

    def discard(self) -> None:
        """End a server that forked nothing (a scenario that failed its checks, or one whose
        nodes all start otherwise), at once, mid-preload too."""
        if self.p.poll() is None:
            self.p.terminate()
        self.close()


class ForkedProcess:
    """A node forked by the :class:`ForkServer`, with the part of ``subprocess.Popen``'s
    interface the launcher uses (``pid``, ``args``, ``poll``, ``wait``, ``returncode``)."""

    def __init__(self, server: ForkServer, pid: int, args: list[str]):
        self.server, self.pid, self.args = server, pid, args

    @property
    def returncode(self) -> int | None:
        s = self.server
        with s.cond:
            if self.pid in s.codes:
                return s.codes[self.pid]
            if s.gone and not _exists(self.pid):    # ended after the server: its status is lost
                s.codes[self.pid] = 1
                return 1
        return None

    def poll(self) -> int | None:
        return self.returncode

    @property
    def cpu_s(self) -> float | None:
        """The CPU time it used, user and system [s], once it has ended (None before)."""
        return self.server.cpu_s.get(self.pid)

    def wait(self, timeout: float | None = None) -> int:
        t_end = None if timeout is None else time.monotonic() + timeout
        s = self.server
        with s.cond:
            while self.returncode is None:
                left = None if t_end is None else t_end - time.monotonic()
                if left is not None and left <= 0:
                    raise subprocess.TimeoutExpired(self.args, timeout)
                s.cond.wait(0.05 if left is None else min(left, 0.05))
        return self.returncode


def _exists(pid: int) -> bool:
    """Whether ``pid`` runs (a zombie no longer does: its new parent may never reap it)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat[stat.rfind(")") + 2:][:1] not in ("Z", "X")


def _start_container(entries: list[dict], launch_dir: Path, logs: dict, env: dict) -> subprocess.Popen:
    """``nodes.container`` with these nodes; its output in ``sim.log``, which each node's
    ``<node>.log`` links to (readers of ``plant.log`` find the plant's lines there)."""
    spec = launch_dir / "sim.container.yaml"
    spec.write_text(yamlio.dump({"nodes": entries}, sort_keys=False))
    for e in entries:
        (launch_dir / f"{e['name']}.log").symlink_to("sim.log")
    return _start([sys.executable, "-m", "marsis_sim.nodes.container", str(spec)], "sim", launch_dir, logs, env,
                  hold_signals=True)


def _last_error(log: Path, node: str) -> str:
    """``: <what>`` of the last ``[ERROR]`` or ``[FATAL]`` line the node logged (why it
    stopped), or nothing."""
    try:
        lines = log.read_text(errors="replace").splitlines()
    except OSError:
        return ""
    for line in reversed(lines):
        m = re.match(rf"\[ERROR\] \[[\d.]+\] \[{re.escape(node)}\]: (.*)|\[FATAL\] (.*)", line)
        if m:
            return f": {m[1] or m[2]}"
    return ""


def _exit_words(rc: int) -> str:
    """A node's exit in words: ``exited with status 2``, ``was killed by SIGKILL``."""
    if rc < 0:
        try:
            return f"was killed by {signal.Signals(-rc).name}"
        except ValueError:
            return f"was killed by signal {-rc}"
    return f"exited with status {rc}"


def _die_with_launcher(parent_pid: int, hold_signals: bool = False):
    """A ``preexec_fn``: the node gets SIGINT (its clean stop: the recorder closes its bag) when
    the launcher dies, even by SIGKILL (Linux ``prctl(PR_SET_PDEATHSIG)``). ``hold_signals``
    (a simulator node, which unblocks them in ``nodes.hold_stop_signals``): SIGINT and SIGTERM
    start blocked, so that a stop during the interpreter's start waits for the node's handler."""
    def setup():
        if hold_signals:
            signal.pthread_sigmask(signal.SIG_BLOCK, NODE_STOP_SIGNALS)
        try:
            ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGINT))     # PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            return
        if os.getppid() != parent_pid:        # the launcher died before the call took effect
            os._exit(1)
    return setup


def _stop_all(ps: list, timeout_s: float = 10.0) -> None:
    """SIGINT to every process at once; SIGKILL to any still alive after ``timeout_s``."""
    live = [p for p in ps if p.poll() is None]
    for p in live:
        try:
            os.killpg(p.pid, signal.SIGINT)
        except ProcessLookupError:
            pass
    t_end = time.monotonic() + timeout_s
    for p in live:
        try:
            p.wait(timeout=max(0.0, t_end - time.monotonic()))
        except subprocess.TimeoutExpired:
            _stop(p, 0.0)


def _stop(p: subprocess.Popen, timeout_s: float = 10.0) -> None:
    if p.poll() is not None:
        return
    try:
        os.killpg(p.pid, signal.SIGINT)
        p.wait(timeout=timeout_s)
    except (subprocess.TimeoutExpired, ProcessLookupError):
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        p.wait()
