"""The MARSIS software-in-the-loop pytest plugin (registered through the ``pytest11`` entry
point of the ``marsis_sim`` package): a ``marsis_sil`` fixture for your controller's tests.

    def test_my_controller_meets_the_paper(marsis_sil):
        r = marsis_sil("python my_controller.py")          # any command; None: the shipped ADCS
        assert r.passed, r.table()
        assert r.metrics["axes"]["pitch"]["peak_error_deg"] < 0.15

``marsis_sil(controller=None, scenario=None, requirements=None, faults=None)`` runs the
scenario (default: the paper's closed loop) with every node as its own process, keeps the bag
under the test's ``tmp_path`` and returns a :class:`marsis_sim.sil.harness.SilResult`
(``code``, ``verdicts``, ``metrics``, ``bag_dir``, ``table()``). The module imports
``marsis_sim`` only when the fixture is used, so that loading the plugin never decides which
copy of the package a test session imports.
"""
import pytest


@pytest.fixture
def marsis_sil(tmp_path):
    def run(controller=None, scenario=None, requirements=None, faults=None, **kw):
        from marsis_sim.sil.harness import run_sil
        return run_sil(controller, scenario, requirements, faults, out_dir=tmp_path / "bags", **kw)
    return run
