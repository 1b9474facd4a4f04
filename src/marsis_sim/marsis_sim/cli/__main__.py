"""``python -m marsis_sim.cli``: the ``marsis`` command."""
import signal
import sys

from . import main

code = main()
# a command that has finished exits with its own status: a Ctrl-C that lands while the
# interpreter shuts down (its threads joined, its files closed) changes nothing any more
for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
    signal.signal(sig, signal.SIG_IGN)
sys.exit(code)
