"""The node fork server: one process that imports, once, the libraries every shipped node
starts with (numpy, rclpy, the message packages and their type supports), then forks each node's process from itself on the launcher's request.

On two cores, five interpreters importing the same 0.2-0.4 s of libraries side by side were
most of a run's start; a forked node starts with them in memory. Each node is still a
process of its own (its own pid, process group, log, DDS participant and parent-death
signal); ``ps`` shows it under the command line it would have had (``setproctitle``).

It imports nothing of the simulator or of the flight software (whose process is forked
from it too): the flight software meets the simulator only through topics.

Run as a script with ``python -P <this file>`` (not ``-m``, which would import the package
first; ``-P`` keeps this directory off ``sys.path``). Protocol (JSON lines): the launcher writes ``{"module", "args", "log", "env", "hold", "title"}`` on
the server's stdin and reads ``{"pid"}`` (or ``{"error"}``) on its stdout, and, as the
children end, ``{"exit": pid, "code": c, "cpu_s": t}`` (``c`` as
:attr:`subprocess.Popen.returncode`: negative for a signal; ``t`` the CPU time the node used,
user and system [s]). EOF on stdin, or the launcher's death (its parent-death signal),
ends the server: the nodes still running then get theirs (SIGINT, their clean stop).
"""
from __future__ import annotations

import ctypes
import importlib
import json
import os
import runpy
import selectors
import signal
import sys
import traceback

#: imported once in the server: what every node imports (no marsis_sim, no marsis_adcs). Not
#: what only some import (SciPy's linear algebra, 0.2 s, for the plant's and the scene's
#: modes; the recorder's MCAP writer): the server's imports are the start's one serial part,
#: and those two nodes import SciPy side by side on two cores (a 2 s run 0.2 s sooner)
PRELOAD = ("numpy", "yaml", "rclpy", "rclpy.node", "rclpy.qos",
           "rclpy.serialization", "rclpy.executors", "rclpy.experimental", "rclpy.clock",
           "builtin_interfaces.msg", "std_msgs.msg", "geometry_msgs.msg", "rosgraph_msgs.msg",
           "visualization_msgs.msg", "tf2_msgs.msg", "marsis_msgs.msg")
STOPS = (signal.SIGINT, signal.SIGTERM)
PR_SET_PDEATHSIG = 1


def preload(names=PRELOAD) -> None:
    """Import ``names`` and load the type support of every message class they define (what
    a node's first publisher or subscription would load)."""
    for name in names:
        mod = importlib.import_module(name)
        if name.endswith(".msg"):
            for attr in dir(mod):
                cls = getattr(mod, attr)
                load = getattr(type(cls), "__import_type_support__", None)
                if isinstance(cls, type) and load is not None:
                    load()
    import setproctitle           # its first use moves environ off the memory of argv: here, once,
    setproctitle.setproctitle(setproctitle.getproctitle())   # so that a child's title has that room
    # rclpy's logger finds its caller with inspect.getframeinfo, which maps every module in
    # sys.modules to its file on first use (a realpath each: 0.05-0.08 s in a node here):
    # done once here, every child inherits the table
    import inspect
    inspect.getframeinfo(inspect.currentframe())


def _child(req: dict, server_pid: int, keep_open: list[int], ready_w: int) -> None:
    """In the forked child: the process the launcher's ``subprocess.Popen`` would have made
    (own session, stdio on the node's log, parent-death SIGINT, the stop signals held for a
    simulator node), then the module run as ``__main__``. Never returns."""
    code = 1
    try:
        os.environ.clear()                        # the run's (its domain id): the server started before it
        os.environ.update(req["env"])
        signal.set_wakeup_fd(-1)
        for s in (*STOPS, signal.SIGCHLD, signal.SIGHUP):
            signal.signal(s, signal.SIG_DFL)
        for fd in keep_open:
            os.close(fd)
        os.setsid()
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(signal.SIGINT))
        if os.getppid() != server_pid:            # the server died before the call took effect
            os._exit(1)
        log = os.open(req["log"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        null = os.open(os.devnull, os.O_RDONLY)
        os.dup2(null, 0)
        os.dup2(log, 1)
        os.dup2(log, 2)
        os.close(log)
        os.close(null)
        import setproctitle
        setproctitle.setproctitle(req["title"])
        os.write(ready_w, b"1")                   # its own process group from now on
        os.close(ready_w)
        # a simulator node unblocks its stop signals itself (nodes.hold_stop_signals); any
        # other has them as a fresh process would
        signal.pthread_sigmask(signal.SIG_SETMASK, set(STOPS) if req["hold"] else set())
        sys.argv = [req["module"], *req["args"]]
        runpy.run_module(req["module"], run_name="__main__", alter_sys=True)
        code = 0
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        if not isinstance(exc.code, (int, type(None))):
            print(exc.code, file=sys.stderr)
    except BaseException:                          # noqa: BLE001 (the node's traceback, in its log)
        traceback.print_exc()
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code)


def serve() -> None:
    out = os.fdopen(os.dup(1), "w", buffering=1)  # the protocol; the server's own prints to stderr
    os.dup2(2, 1)
    for s in STOPS:                               # the launcher's death (PR_SET_PDEATHSIG) or a stop
        signal.signal(s, lambda *_: os._exit(0))
    preload()
    wake_r, wake_w = os.pipe()
    os.set_blocking(wake_w, False)
    signal.set_wakeup_fd(wake_w)
    signal.signal(signal.SIGCHLD, lambda *_: None)
    sel = selectors.DefaultSelector()
    sel.register(0, selectors.EVENT_READ)
    sel.register(wake_r, selectors.EVENT_READ)
    me, buf = os.getpid(), b""

    def reap():
        while True:
            try:
                pid, status, use = os.wait4(-1, os.WNOHANG)
            except ChildProcessError:
                return
            if pid == 0:
                return
            out.write(json.dumps({"exit": pid, "code": os.waitstatus_to_exitcode(status),
                                  "cpu_s": use.ru_utime + use.ru_stime}) + "\n")

    def fork(req: dict) -> dict:
        ready_r, ready_w = os.pipe()
        old = signal.pthread_sigmask(signal.SIG_BLOCK, {*STOPS, signal.SIGCHLD})
        pid = os.fork()
        if pid == 0:
            os.close(ready_r)
            _child(req, me, [out.fileno(), wake_r, wake_w, sel.fileno()], ready_w)
        signal.pthread_sigmask(signal.SIG_SETMASK, old)
        os.close(ready_w)
        ok = os.read(ready_r, 1)                  # the child's own session is made
        os.close(ready_r)
        return {"pid": pid} if ok else {"pid": pid, "error": "the node's process ended as it started"}

    while True:
        for key, _ in sel.select():
            if key.fd == wake_r:
                try:
                    os.read(wake_r, 4096)
                except BlockingIOError:
                    pass
                continue
            data = os.read(0, 65536)
            if not data:                          # the launcher is done (or gone)
                reap()
                os._exit(0)
            buf += data
            while b"\n" in buf:
                line, buf = buf.split(b"\n", 1)
                try:
                    reply = fork(json.loads(line))
                except (OSError, ValueError, KeyError) as exc:
                    reply = {"error": f"{type(exc).__name__}: {exc}"}
                out.write(json.dumps(reply) + "\n")
        reap()


if __name__ == "__main__":
    serve()
