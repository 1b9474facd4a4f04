"""``make bench``: speed goals measured side by side (see run_all)."""
import glob
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def use_installed_packages() -> None:
    """Import marsis_sim and marsis_adcs from ros_ws/install (what the nodes run, with the
    compiled ETDRK4 step), else from src/."""
    paths = []
    for pkg in ("marsis_sim", "marsis_adcs"):
        inst = sorted(glob.glob(str(ROOT / "ros_ws/install" / pkg / "lib/python3*/site-packages")))
        paths.append(inst[0] if inst else str(ROOT / "src" / pkg))
    sys.path[:0] = [p for p in paths if p not in sys.path]
