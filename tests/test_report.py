"""``marsis report`` (issue #8): the paper's scenarios run as ROS runs, analysed from their
bags, every published number in one Markdown table with a verdict; a second report reuses
the bags."""
from __future__ import annotations

import re

import pytest

from conftest import CONFIG, marsis_cli

pytestmark = pytest.mark.integration


def rows(md: str) -> dict[str, list[str]]:
    out = {}
    for line in md.splitlines():
        if line.startswith("| ") and not line.startswith("| item") and not line.startswith("|---"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            out[cells[0]] = cells
    return out


def test_report_holds_every_published_number_with_a_verdict(tmp_path):
    import yaml
    r = marsis_cli("report", "--out", str(tmp_path), "--quiet", timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    md = (tmp_path / "report.md").read_text()
    table = rows(md)
    ref = yaml.safe_load((CONFIG / "paper_reference.yaml").read_text())
    # every Table 2 integrated flexible mode, every Table 4 entry, the text's numbers
    assert sum(1 for k in table if k.startswith("Table 2 integrated mode")) == 20
    assert sum(1 for k in table if k.startswith("Table 4 closed-loop pole, mode")) == len(ref["table4"]["mode"])
    assert len([k for k in table if k.startswith(("fixed-free", "free-free"))]) == 8
    assert len([k for k in table if k.endswith(("kp_nm_per_rad", "kd_nms_per_rad"))]) == 6
    for k, cells in table.items():
        assert cells[5] in ("agrees", "close", "differs", "not evaluable", "no published value"), (k, cells)
        if cells[5] in ("differs", "not evaluable"):
            assert cells[9], f"{k}: differs without a why"
    # the paper's scenarios run the calibrated set: the recorded open loop rings at the paper's
    # 0.0835 Hz; the predictive runs beside them (the mass budget's bus) do not
    assert "Verdicts are for the `calibrated` set" in md and "NOT realisable" in md
    bus = table["open loop: bus oscillation (2 %)"]
    assert bus[1] == "0.0835" and bus[5] == "agrees" and abs(float(bus[2]) / 0.0835 - 1) < 0.02
    assert abs(float(bus[6]) / 0.0835 - 1) > 0.2 and bus[7].startswith("+")          # predictive: 0.12 Hz
    assert table["tested 20 m boom, first mode (measured)"][5] == "agrees"
    exp = next(c for k, c in table.items() if k.startswith("Table 4 experimental, mode 11"))
    assert abs(float(exp[2]) / 0.081 - 1) > 0.02 and exp[5] == "close"   # 0.0835 against the measured 0.081
    # the explanations are computed: the pitch pole the settling row quotes is the audit's
    settle = table["closed loop 2 %: settling to 1 arcsec after the input"]
    assert re.search(r"pitch pole at 0\.0\d{3} Hz with damping 0\.\d{3}", settle[9]), settle
    assert "near 0.05 Hz" not in md and "physical set" not in md
    # the residual: the recorded fit agrees with the linear model's poles; the yaw statement says why
    fit = [c for k, c in table.items() if "recorded fit vs the linear model" in k]
    assert len(fit) == 2 and all(float(c[2]) < 1.0 for c in fit), fit
    yaw = next(c for k, c in table.items() if "0.125 Hz residual" in k)
    assert yaw[5] == "not evaluable" and "mirror-symmetric" in yaw[9]
    assert table["pitch kp_nm_per_rad"][2] == "170.28" and table["pitch kp_nm_per_rad"][5] == "agrees"
    # the 475 rpm / 1.66 N m s contradiction is said
    assert "cannot both hold" in table["closed loop 2 %: pitch wheel peak speed"][9]
    sections = re.findall(r"^## (Table \d|Text)$", md, re.M)
    assert sections == ["Table 1", "Table 2", "Table 3", "Table 4", "Text"], sections      # in order
    rms = [c for k, c in table.items() if "RMS" in k]
    assert rms and all(c[1] == "- (target 0)" for c in rms), rms                        # no "paper 0"
    m = re.search(r"Verdicts \((\d+) numbers\): (\d+) agree", md)
    assert m and int(m[1]) == len(table) and int(m[2]) > 10
    for fig in re.findall(r"\]\((figures/[^)]+\.png)\)", md):
        assert (tmp_path / fig).stat().st_size > 10_000
    assert "figures/fig_pitch.png" in md
    # a second report reuses the seven bags
    r = marsis_cli("report", "--out", str(tmp_path), "--quiet", timeout=600)
    assert r.returncode == 0 and r.stdout.count("report: reusing") == 7, r.stdout


def test_an_interrupted_report_exits_128_plus_the_signal_and_keeps_its_bags(tmp_path):
    """Even started in the background from a script (SIGINT inherited ignored)."""
    import os
    import signal
    import subprocess
    import sys
    import time
    import marsis_sim
    pkg = str(__import__("pathlib").Path(marsis_sim.__file__).resolve().parents[1])
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([pkg, os.environ.get("PYTHONPATH", "")]))
    p = subprocess.Popen([sys.executable, "-m", "marsis_sim.cli", "report", "--out", str(tmp_path), "--quiet"],
                         env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    t_end = time.monotonic() + 120
    while time.monotonic() < t_end and not (tmp_path / "bags").is_dir():
        time.sleep(0.1)
    time.sleep(2.0)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 130, (out, err)
    assert err.strip().splitlines()[-1].startswith("marsis: ") and "interrupted" in err
    for d in (tmp_path / "bags").iterdir():                        # no bag left unclosed
        assert (d / "metadata.yaml").is_file(), d
