"""The flight software leaves within STUCK_AFTER_STOP_S of a stop signal even when its
executor never returns to Python (rclpy's EventsExecutor was once seen spinning at full CPU
after a SIGINT, until the launcher's SIGKILL 10 s later)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import CONFIG

pytestmark = pytest.mark.integration

STUCK = """
import time, rclpy.experimental
from marsis_adcs import adcs_node
make = rclpy.experimental.EventsExecutor


class Stuck:                         # the executor never returning: the loop never sees its flag
    def __init__(self):
        self.ex = make()

    def add_node(self, node):
        self.ex.add_node(node)

    def spin_once(self, timeout_sec=None):
        print("spinning", flush=True)
        time.sleep(30.0)

    def shutdown(self):
        self.ex.shutdown()


rclpy.experimental.EventsExecutor = Stuck
adcs_node.main()
"""

def test_a_stuck_executor_still_leaves_soon_after_the_stop_signal():
    files = [CONFIG / f for f in ("timing.yaml", "spacecraft.yaml", "adcs_inertia_calibrated.yaml", "adcs.yaml")]
    args = ["--ros-args", "-r", "__node:=adcs"] + [x for f in files for x in ("--params-file", str(f))]
    env = dict(os.environ, ROS_DOMAIN_ID="97", ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    p = subprocess.Popen([sys.executable, "-c", STUCK, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, env=env)
    try:
        assert p.stdout.readline().strip() == "spinning"
        t = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=8)
        took = time.monotonic() - t
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 0 and 1.9 < took < 4.0, (p.returncode, took, err)
    assert "still stopping 2 s after the stop signal" in err
