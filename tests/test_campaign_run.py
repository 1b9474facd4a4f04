"""Running campaigns: the same rows whatever the engine, its workers or the order batches
finish in; a campaign that grows keeps its first cases; an interrupted one resumes to the
rows of an uninterrupted one; a killed Dask worker, a case that raises and one that hangs
leave a complete campaign with the failures as rows with their reasons."""
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest

from campaign_specs import HELPERS, write_spec
from conftest import ROOT

sys.path.insert(0, str(HELPERS))

pytestmark = pytest.mark.integration

VOLATILE = ("wall_s", "trace", "reason", "bag")


def run(spec_path, out, *args, timeout=300, check=True):
    r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", "campaign", "run", str(spec_path), "--out", str(out),
                        "--quiet", *args], capture_output=True, text=True, timeout=timeout, cwd=ROOT)
    if check:
        assert r.returncode == 0, r.stdout + r.stderr
    return r


def rows(out) -> pd.DataFrame:
    from marsis_sim.campaign import load
    df = load(out)
    return df.drop(columns=[c for c in df.columns if c in VOLATILE or c.startswith("time.")]).reset_index(drop=True)


def same_rows(a: pd.DataFrame, b: pd.DataFrame) -> None:
    assert list(a["case"]) == list(b["case"])
    assert set(a.columns) == set(b.columns)
    pd.testing.assert_frame_equal(a[sorted(a.columns)], b[sorted(b.columns)], check_exact=True)


@pytest.fixture(scope="module")
def spec(tmp_path_factory):
    return write_spec(tmp_path_factory.mktemp("spec"), cases=12)


@pytest.fixture(scope="module")
def reference(spec, tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "local1"
    run(spec, out, "--workers", "1")
    return rows(out)


def test_local_one_worker_two_workers_and_dask_give_the_same_rows(spec, reference, tmp_path):
    """Values, metrics and verdicts, bit for bit, with 1 and 2 local workers and a Dask
    LocalCluster of 2; and they are 12 different cases, which draw what the spec says."""
    run(spec, tmp_path / "local2", "--workers", "2")
    same_rows(reference, rows(tmp_path / "local2"))
    run(spec, tmp_path / "dask2", "--engine", "dask", "--workers", "2")
    same_rows(reference, rows(tmp_path / "dask2"))
    assert reference["draw.structural_damping"].nunique() == 12
    assert (reference["status"] == "ok").all()
    applied = reference["applied.structural_damping.nodes.plant.vehicle.damping_ratio"]
    np.testing.assert_array_equal(applied, reference["draw.structural_damping"])     # read back as drawn
    kd = reference["applied.pitch_kd.nodes.adcs.gains.pitch.kd_nms_per_rad"] / reference["draw.pitch_kd"]
    np.testing.assert_allclose(kd, 395.82, rtol=1e-12)                              # scale x Table 3's kd
    assert reference["m.axes.pitch.peak_error_deg"].std() > 0


def test_growing_a_campaign_keeps_its_first_cases(spec, reference, tmp_path):
    out = tmp_path / "grow"
    run(spec, out, "--cases", "6")
    run(spec, out, "--cases", "12", "--resume")
    same_rows(reference, rows(out))


def test_an_interrupted_campaign_resumes_to_the_uninterrupted_rows(spec, reference, tmp_path):
    """Ctrl-C after the first batch, as a terminal sends it (to the whole process group, the
    case processes too): exit 130, no traceback, the finished batches kept; the printed resume
    command runs the rest only (the manifest says which), and the rows are the uninterrupted
    campaign's. (120 cases, 30 batches: the signal lands with most of them still to run.)"""
    import re
    out = tmp_path / "cut"
    p = subprocess.Popen([sys.executable, "-m", "marsis_sim.cli", "campaign", "run", str(spec), "--out", str(out),
                          "--quiet", "--workers", "1", "--cases", "120"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, start_new_session=True)
    t0 = time.monotonic()
    while not list((out / "results").glob("batch_*.parquet")) and time.monotonic() - t0 < 120:
        time.sleep(0.05)
    os.killpg(p.pid, signal.SIGINT)
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == 130, stdout
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr, stderr
    m = re.search(r"`marsis (campaign run .* --resume)`", stdout)
    assert m, stdout
    assert "--cases 120" in m[1], m[1]
    first = rows(out)
    assert 0 < len(first) < 120
    r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", *m[1].split(), "--quiet"], cwd=ROOT,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    done = rows(out)
    assert list(done["case"]) == list(range(120))
    same_rows(reference, done.iloc[:12].reset_index(drop=True))        # a case's row whatever the total
    import json
    batches = [json.loads(line) for line in (out / "manifest.jsonl").read_text().splitlines()
               if '"event": "batch"' in line]
    ran = [c for b in batches for c in b["cases"]]
    assert sorted(ran) == list(range(120))                    # each case once


def test_a_resume_is_refused_when_the_spec_changed(spec, reference, tmp_path):
    """A change of what the cases are (the seed) is refused, naming it; a change of how they
    are run (batch_cases, case_timeout_s: no row depends on them) resumes to the same rows."""
    import shutil
    s2 = tmp_path / "spec2" / spec.name
    s2.parent.mkdir()
    shutil.copy(spec, s2)
    out = tmp_path / "changed"
    run(s2, out, "--cases", "4")
    text = s2.read_text()
    assert "batch_cases: 4" in text and "case_timeout_s: 60" in text
    s2.write_text(text.replace("batch_cases: 4", "batch_cases: 3").replace("case_timeout_s: 60", "case_timeout_s: 90"))
    run(s2, out, "--resume")
    same_rows(reference, rows(out))
    s2.write_text(s2.read_text().replace("seed: 4", "seed: 5"))
    r = run(s2, out, "--resume", check=False)
    assert r.returncode == 2
    assert "cannot resume" in r.stderr and "campaign.seed: 4 -> 5" in r.stderr, r.stderr


def test_a_case_that_raises_or_hangs_is_a_row_with_its_reason(tmp_path):
    """Among good cases, one whose controller raises and one whose controller hangs: the
    campaign completes; the first is 'error' with the exception, the second 'timeout' (its
    process killed); every other case is the row it has alone."""
    from campaign_controllers import HANGS_KP, RAISES_KP
    from marsis_sim.campaign.spec import CampaignSpec
    disp = {"run_length": {"path": "scenario.duration_s", "value": {"dist": "fixed", "value": 10.0}},
            "pitch_kp": {"path": "nodes.adcs.gains.pitch.kp_nm_per_rad",
                         "value": {"dist": "choice", "values": [170.28, 150.0, RAISES_KP, HANGS_KP],
                                   "weights": [3, 3, 1, 1]}}}
    f = write_spec(tmp_path, "bad", cases=9, dispersions=disp, case_timeout_s=3,
                   controller=f"{HELPERS / 'campaign_controllers.py'}:misbehaving")
    spec = CampaignSpec.load(f)
    kps = [spec.draws(i)["pitch_kp"] for i in range(9)]
    assert RAISES_KP in kps and HANGS_KP in kps
    run(f, tmp_path / "out", "--workers", "2", timeout=240)
    df = rows(tmp_path / "out")
    assert list(df["case"]) == list(range(9))
    from marsis_sim.campaign import load
    full = load(tmp_path / "out")
    for i, kp in enumerate(kps):
        st, why = full["status"][i], full["reason"][i]
        if kp == RAISES_KP:
            assert st == "error" and "a planted controller failure" in why, (st, why)
        elif kp == HANGS_KP:
            assert st == "timeout" and "case_timeout_s = 3" in why, (st, why)
        else:
            assert st == "ok", (i, st, why)


def test_a_killed_dask_worker_loses_no_case_and_counts_none_twice(spec, reference, tmp_path):
    """A worker of the LocalCluster killed while it runs a batch: Dask runs its batch again on
    a worker, and the rows are the reference's, each once."""
    import psutil
    out = tmp_path / "killed"
    p = subprocess.Popen([sys.executable, "-m", "marsis_sim.cli", "campaign", "run", str(spec), "--out", str(out),
                          "--quiet", "--engine", "dask", "--workers", "2"], cwd=ROOT, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    me = psutil.Process(p.pid)
    killed = None
    t0 = time.monotonic()
    while killed is None and time.monotonic() - t0 < 120 and p.poll() is None:
        # a worker that runs a case: a child of the coordinator with a case process of its own
        # (multiprocessing's spawn_main); a worker's other children (its resource tracker) come
        # with its start, and one killed then is a cluster that fails to start, not this test
        for child in me.children():
            try:
                if any("spawn_main" in " ".join(c.cmdline()) for c in child.children()):
                    child.kill()
                    killed = child.pid
                    break
            except psutil.NoSuchProcess:
                pass
        time.sleep(0.02)
    stdout, stderr = p.communicate(timeout=240)
    assert killed is not None, "no worker was seen running a case"
    assert p.returncode == 0, stdout + stderr
    same_rows(reference, rows(out))


def test_a_running_dask_scheduler_takes_the_campaign(spec, reference, tmp_path):
    """--scheduler ADDRESS: a cluster started elsewhere (its workers daemonic, as Dask starts
    them by default: the cases then run in the workers' own threads) gives the same rows."""
    code = ("import sys, distributed\n"
            "c = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,"
            " silence_logs=40)\n"
            "print(c.scheduler_address, flush=True)\n"
            "sys.stdin.read()\n")
    cluster = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                               text=True, cwd=ROOT)
    try:
        address = cluster.stdout.readline().strip()
        assert address.startswith("tcp://"), address
        run(spec, tmp_path / "sched", "--engine", "dask", "--scheduler", address)
    finally:
        cluster.stdin.close()
        cluster.wait(timeout=60)
    same_rows(reference, rows(tmp_path / "sched"))


def test_a_dead_scheduler_address_is_one_line_and_writes_nothing(spec, tmp_path):
    """No scheduler at the address: one line naming it within --connect-timeout, exit 2, no
    output directory (a second run is not refused); --scheduler without --engine dask too."""
    out = tmp_path / "dead"
    t0 = time.monotonic()
    r = run(spec, out, "--engine", "dask", "--scheduler", "tcp://127.0.0.1:9", "--connect-timeout", "1", check=False)
    assert r.returncode == 2 and time.monotonic() - t0 < 20, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "tcp://127.0.0.1:9" in lines[0] and "--connect-timeout" in lines[0], r.stderr
    assert not out.exists()
    r = run(spec, out, "--scheduler", "tcp://127.0.0.1:9", check=False)
    assert r.returncode == 2 and "add --engine dask" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not out.exists()


def test_a_scheduler_killed_mid_run_is_one_line_and_resumes(spec, reference, tmp_path):
    """A `dask scheduler` with two `dask worker` processes, the scheduler killed once a batch
    is written: one line naming it with the resume command (exit 1), the finished batches
    kept; that command, with a new scheduler at another port, gives the reference's rows."""
    import re
    import socket

    def cluster():
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        addr = f"tcp://127.0.0.1:{port}"
        bin_ = os.path.dirname(sys.executable)
        sched = subprocess.Popen([f"{bin_}/dask", "scheduler", "--host", "127.0.0.1", "--port", str(port),
                                  "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                 start_new_session=True)
        workers = [subprocess.Popen([f"{bin_}/dask", "worker", addr, "--nworkers", "1", "--nthreads", "1",
                                     "--no-dashboard", "--no-nanny"], stdout=subprocess.DEVNULL,
                                    stderr=subprocess.DEVNULL, start_new_session=True) for _ in range(2)]
        return addr, sched, workers

    def stop(procs):
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
            p.wait(timeout=30)
    out = tmp_path / "sched_killed"
    addr, sched, workers = cluster()
    try:
        p = subprocess.Popen([sys.executable, "-m", "marsis_sim.cli", "campaign", "run", str(spec), "--out", str(out),
                              "--quiet", "--engine", "dask", "--scheduler", addr, "--connect-timeout", "30",
                              "--cases", "40"],
                             cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        t0 = time.monotonic()
        while not list((out / "results").glob("batch_*.parquet")) and time.monotonic() - t0 < 120 \
                and p.poll() is None:
            time.sleep(0.05)
        os.killpg(sched.pid, signal.SIGKILL)
        _, err = p.communicate(timeout=120)
    finally:
        stop([sched, *workers])
    assert p.returncode == 1, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and addr in lines[0] and "Traceback" not in err, err
    m = re.search(r"`(marsis campaign run .* --resume)`", lines[0])
    assert m and "--scheduler" in m[1] and "--cases 40" in m[1], lines[0]
    kept = rows(out)
    assert 0 < len(kept) < 40
    addr2, sched2, workers2 = cluster()
    try:
        words = m[1].split()[1:]
        words[words.index("--scheduler") + 1] = addr2
        r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", *words, "--quiet"], cwd=ROOT,
                           capture_output=True, text=True, timeout=300)
    finally:
        stop([sched2, *workers2])
    assert r.returncode == 0, r.stdout + r.stderr
    got = rows(out)
    assert list(got["case"]) == list(range(40)) and (got["status"] == "ok").all()
    same_rows(reference, got[got["case"] < 12].reset_index(drop=True))       # a grown campaign's first cases
