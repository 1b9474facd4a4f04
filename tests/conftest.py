"""Test configuration: the workspace paths, and helpers to load the versioned parameters."""
from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "ros_ws" / "config"
SCENARIOS = ROOT / "ros_ws" / "scenarios"
os.environ.setdefault("MARSIS_ROOT", str(ROOT))
# the pure libraries are importable straight from src/ (integration tests use ros_ws/install)
# (not when src/ holds the packages themselves, as in the flattened copy `make mutate` runs)
for pkg in ("marsis_sim", "marsis_adcs"):
    p = ROOT / "src" / pkg
    if (p / pkg).is_dir() and str(p) not in sys.path:
        sys.path.insert(0, str(p))


def epoch_ns() -> int:
    """The mission epoch of the shipped parameter files [ns since 1970]: ROS time = it + sim time."""
    from marsis_sim.params import node_parameters
    from marsis_sim.physics.epoch import epoch_ns as parse
    return parse(node_parameters(CONFIG / "timing.yaml", "plant").get("epoch_utc"))


def plant_params(**overrides):
    """The plant's parameters of the default (``predictive``) set, with nested overrides per section."""
    from marsis_sim.params import plant_parameters
    return plant_parameters("predictive", CONFIG, **overrides)


def vehicle(set_name: str = "predictive", **changes):
    """The integrated vehicle of a parameter set, with optional ``VehicleParams`` changes."""
    from dataclasses import replace
    from marsis_sim.params import plant_parameters
    from marsis_sim.physics.vehicle.model import Vehicle, VehicleParams
    v = VehicleParams.from_dict(plant_parameters(set_name, CONFIG))
    return Vehicle(replace(v, **changes) if changes else v)


def adcs_params():
    from marsis_adcs.config import load_params_files
    return load_params_files([CONFIG / f"{f}.yaml" for f in ("timing", "spacecraft", "adcs")])


@pytest.fixture
def plant_p():
    return plant_params()


@pytest.fixture
def adcs_p():
    return adcs_params()


def marsis_cli(*args, timeout=120, cwd=None):
    """``python -m marsis_sim.cli ARGS`` on the package the tests import (src/, or a mutated copy),
    from the repository (or ``cwd``)."""
    import subprocess
    import marsis_sim
    pkg = str(Path(marsis_sim.__file__).resolve().parents[1])
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([pkg, os.environ.get("PYTHONPATH", "")]))
    return subprocess.run([sys.executable, "-m", "marsis_sim.cli", *args], capture_output=True,
                          text=True, timeout=timeout, cwd=cwd or ROOT, env=env)


@pytest.fixture
def installed_kernel(monkeypatch):
    """The compiled ETDRK4 step that the bootstrap built into ros_ws/install, plugged into
    ``marsis_sim.physics.vehicle.kernel`` (the library tests import ``src/``, which has no
    compiled module): an in-process plant then steps exactly as the plant node does. In a tree
    with no ros_ws/install (``make mutate``'s copy) the nodes run ``src/`` too: nothing to plug."""
    import glob
    import importlib.util
    import shutil
    from marsis_sim.physics.vehicle import kernel
    if not (ROOT / "ros_ws/install").is_dir():    # a tree without a build (make mutate's copy):
        return None                              # its nodes run src/, the Python step, as here
    so = sorted(glob.glob(str(ROOT / "ros_ws/install/marsis_sim/lib/python3*/site-packages/marsis_sim/"
                              "physics/vehicle/_etdrk4*.so")))
    if not so:
        if shutil.which("cc") or shutil.which("gcc"):
            pytest.fail("a C compiler is present but the bootstrap built no _etdrk4 extension "
                        "(see ros_ws/colcon_build.log)")
        pytest.skip("no C compiler: the plant uses the Python step")
    spec = importlib.util.spec_from_file_location("marsis_sim.physics.vehicle._etdrk4", so[0])
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    monkeypatch.setattr(kernel, "_etdrk4", mod)
    monkeypatch.delenv("MARSIS_KERNEL", raising=False)
    return mod
