"""Simulation times as stamps carry them: whole nanoseconds, one time or many."""
import numpy as np

from marsis_sim.physics.epoch import ros_parts, sim_ns, sim_ns_array, sim_parts


def test_many_times_give_the_integers_of_each_time():
    """The array form equals the scalar one on accumulated steps (as the plant's clock runs),
    random times and exact half-nanoseconds (round half to even, as Python's round)."""
    rng = np.random.default_rng(3)
    acc = np.cumsum(np.full(20000, 0.1)) - 0.1
    halves = (np.arange(-4, 5) + 0.5) * 1e-9 + 7.0
    t = np.concatenate([acc, rng.uniform(0.0, 3e5, 20000), halves, [0.0, 1e-9, 24000.05]])
    got = sim_ns_array(t)
    assert got.dtype == np.int64
    want = [sim_ns(float(x)) for x in t]
    assert got.tolist() == want
    assert sim_ns_array([2.5e-9, 3.5e-9]).tolist() == [round(2.5e-9 * 1e9), round(3.5e-9 * 1e9)]


def test_ros_and_simulation_parts_invert_each_other():
    epoch = 1_118_966_400_000_000_000          # 2005-06-17T00:00:00Z
    for t in (0.0, 0.1, 99.9, 24000.123456789):
        sec, ns = ros_parts(t, epoch)
        s2, n2 = sim_parts(sec, ns, epoch)
        assert s2 * 1_000_000_000 + n2 == sim_ns(t)
