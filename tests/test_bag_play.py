"""``marsis play`` (issue #8): a bag played while the recorder records it again gives the same
topics, counts and byte-identical payloads, and keeps the recorded spacing."""
from __future__ import annotations

import os
import signal
import subprocess
import sys

import numpy as np
import pytest

from conftest import CONFIG, ROOT, marsis_cli
from test_loop_integration import DATA_TOPICS, DT, N, launch, scenario

pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("play")
    res = launch(scenario(tmp, "source"), tmp)
    assert res.code == 0, res.message
    return res.bag_dir


def record_while_playing(src, out, *play_args):
    from marsis_sim.launch import acquire_domain_id
    dom, lock = acquire_domain_id()
    env = dict(os.environ, ROS_DOMAIN_ID=str(dom), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    rec = subprocess.Popen([str(ROOT / "ros_ws/install/marsis_sim/lib/marsis_sim/recorder"), "--ros-args",
                            "--params-file", str(CONFIG / "recorder.yaml"), "-p", f"bag_dir:={out}",
                            "-p", "use_sim_time:=true"], env=env, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
    try:
        play = subprocess.run([sys.executable, "-m", "marsis_sim.cli", "play", str(src),
                               "--wait-for-subscribers", "20", *play_args],
                              env=env, capture_output=True, text=True, timeout=120)
    finally:
        rec.send_signal(signal.SIGINT)
        log = rec.communicate(timeout=30)[0]
        lock.close()
    assert play.returncode == 0, play.stdout + play.stderr
    assert rec.returncode == 0, log
    return play.stdout


def test_played_bag_recorded_again_is_byte_identical(recorded, tmp_path):
    from marsis_sim.bag.dataset import open_bag
    out = record_while_playing(recorded, tmp_path / "again", "--rate", "5")
    a, b = open_bag(recorded), open_bag(tmp_path / "again")
    hk = a.topics["/marsis/adcs/housekeeping"].count            # (1 Hz: not one per step)
    assert hk == int(N * DT) + 1 and f"played {8 * (N + 1) + hk} messages" in out, out
    for topic in DATA_TOPICS:
        assert b.topics[topic].count == a.topics[topic].count == N + 1, topic
        assert b.raw(topic)[1] == a.raw(topic)[1], topic                       # byte-identical payloads
        assert b.topics[topic].type == a.topics[topic].type
    # the played /clock drives the second recorder's sim time: its log times are the recorded
    # ones to within the tick the /clock and the data topics race by (delivered on separate topics)
    lag = b["/marsis/attitude"].log_time_ns - a["/marsis/attitude"].log_time_ns
    assert np.median(np.abs(lag)) <= DT * 1e9
    # the recorded spacing, at rate 5, is kept (the second recorder's wall-clock receive times;
    # the timing bound itself is measured by `make bench`, not asserted on a shared machine)
    pub = b["/marsis/attitude"].publish_time_ns * 1e-9
    assert np.median(np.diff(pub)) == pytest.approx(DT / 5, abs=1e-3)
    assert pub[-1] - pub[0] == pytest.approx(N * DT / 5, rel=0.25)


def test_play_a_window_of_topics(recorded, tmp_path):
    from marsis_sim.bag.dataset import open_bag
    record_while_playing(recorded, tmp_path / "part", "--topics", "/clock", "/marsis/attitude",
                         "--start", "0.5", "--duration", "0.49", "--rate", "4")
    b = open_bag(tmp_path / "part")
    assert sorted(t for t in b.topics if b.topics[t].count and t.startswith(("/marsis/a", "/clock"))) == \
        ["/clock", "/marsis/attitude"]
    # the window is in the source bag's log times (its recorder's simulation time at receipt)
    src = open_bag(recorded)
    a = src["/marsis/attitude"]
    rel = a.log_time_ns - src.start_ns
    want = a.step[(rel >= 500_000_000) & (rel <= 990_000_000)].tolist()
    assert b["/marsis/attitude"].step.tolist() == want and 40 <= len(want) <= 60


@pytest.mark.parametrize("args, message", [
    (["nope"], "no such bag"),
    (["BAG", "--rate", "0"], "--rate 0.0: allowed > 0"),
    (["BAG", "--topics", "/nothing"], "no topic /nothing"),
])
def test_play_fails_with_one_line(recorded, args, message):
    r = marsis_cli("play", *[str(recorded) if x == "BAG" else x for x in args])
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and message in r.stderr, r.stderr
