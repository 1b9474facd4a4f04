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
for pkg in ("marsis_sim", "marsis_adcs"):
    p = str(ROOT / "src" / pkg)
    if p not in sys.path:
        sys.path.insert(0, p)


def plant_params(**overrides):
    from marsis_sim.params import deep_update, node_parameters
    p: dict = {}
    for f in ("timing", "spacecraft", "orbit", "plant", "booms_calibrated", "vehicle"):
        deep_update(p, node_parameters(CONFIG / f"{f}.yaml", "plant"))
    return deep_update(p, overrides)


def vehicle(set_file: str = "vehicle.yaml", **changes):
    """The integrated vehicle of a parameter set, with optional ``VehicleParams`` changes."""
    from dataclasses import replace
    from marsis_sim.params import deep_update, node_parameters
    from marsis_sim.physics.vehicle.model import Vehicle, VehicleParams
    p: dict = {}
    for f in ("spacecraft.yaml", "booms_calibrated.yaml", set_file):
        deep_update(p, node_parameters(CONFIG / f, "plant"))
    v = VehicleParams.from_dict(p)
    return Vehicle(replace(v, **changes) if changes else v)


def adcs_params():
    from marsis_adcs.config import load_params_file
    p: dict = {}
    for f in ("timing", "spacecraft", "adcs"):
        for k, v in load_params_file(CONFIG / f"{f}.yaml", "adcs").items():
            p[k] = {**p.get(k, {}), **v} if isinstance(v, dict) else v
    return p


@pytest.fixture
def plant_p():
    return plant_params()


@pytest.fixture
def adcs_p():
    return adcs_params()
