"""A campaign's batch and its manifest record: a coordinator stopped at any point of a
batch's write leaves, after the next resume, both or neither; a line cut in the manifest
never swallows the next record; a batch recorded twice counts once; six interruptions
in a row resume to the uninterrupted campaign, manifest included."""
import json
import signal
import subprocess
import sys
import time

import pytest

from campaign_specs import write_spec
from conftest import ROOT


def _rows(cases):
    return [{"case": c, "status": "ok", "passed": True, "m.x": float(c)} for c in cases]


def _batches(d):
    from marsis_sim.campaign import store
    return {r["file"]: r["cases"] for r in store.batch_records(d)}


def _files(d):
    from marsis_sim.campaign import store
    return {f.name: store.batch_record(f)["cases"] for f in sorted((d / "results").glob("batch_*.parquet"))}


class Stop(BaseException):
    """What a signal does to the coordinator: raised at a point of the write."""


@pytest.mark.parametrize("point", ["before_rename", "after_rename", "mid_record"])
def test_a_stop_at_any_point_of_a_batch_write_leaves_both_or_neither_after_resume(tmp_path, monkeypatch, point):
    from marsis_sim.campaign import store
    d = tmp_path / "c"
    (d / "results").mkdir(parents=True)
    store.append(d, {"event": "campaign", "name": "t"})
    store.write_batch(d, 0, _rows([0, 1]))
    real_replace, real_append = store.os.replace, store.append
    if point == "before_rename":
        monkeypatch.setattr(store.os, "replace", lambda a, b: (_ for _ in ()).throw(Stop()))
    elif point == "after_rename":
        def stop_append(dd, rec):
            raise Stop()
        monkeypatch.setattr(store, "append", stop_append)
    else:
        def cut_append(dd, rec):          # half the line reaches the disk, then the stop
            with open(dd / store.MANIFEST, "a") as fh:
                fh.write(json.dumps(rec)[:17])
            raise Stop()
        monkeypatch.setattr(store, "append", cut_append)
    with pytest.raises(Stop):
        store.write_batch(d, 1, _rows([2, 3]))
    monkeypatch.setattr(store.os, "replace", real_replace)
    monkeypatch.setattr(store, "append", real_append)
    added = store.reconcile(d)                    # what a resume does first
    assert _batches(d) == _files(d)               # both or neither, for every batch
    assert store.done_cases(d) == ({0, 1} if point == "before_rename" else {0, 1, 2, 3})
    assert len(added) == (0 if point == "before_rename" else 1)
    assert store.reconcile(d) == []               # once
    store.write_batch(d, 2, _rows([4]))           # the next record is whole, after a cut line too
    assert _batches(d) == _files(d) and _batches(d)["batch_000002.parquet"] == [4]


def test_a_batch_recorded_twice_counts_once(tmp_path):
    from marsis_sim.campaign import store
    d = tmp_path / "c"
    (d / "results").mkdir(parents=True)
    f = store.write_batch(d, 0, _rows([0, 1, 2]))
    store.append(d, store.batch_record(f))        # the same batch's record again
    assert [r["cases"] for r in store.batch_records(d)] == [[0, 1, 2]]
    assert list(store.load(d)["case"]) == [0, 1, 2]
    assert store.reconcile(d) == []
    # a case in two batch files (a batch Dask ran twice, written under two names): one row,
    # the first file's, and counted once as done
    rows = _rows([2, 3])
    rows[0]["m.x"] = 99.0
    store.write_batch(d, 1, rows)
    df = store.load(d)
    assert list(df["case"]) == [0, 1, 2, 3] and float(df.loc[df["case"] == 2, "m.x"].iloc[0]) == 2.0
    assert store.done_cases(d) == {0, 1, 2, 3}


def test_six_interruptions_in_a_row_resume_to_the_uninterrupted_campaign(tmp_path):
    """SIGINT at a random instant of each of six runs (each resuming the last): the rows, and
    the manifest's batch records, are the uninterrupted campaign's."""
    disp = {"run_length": {"path": "scenario.duration_s", "value": {"dist": "fixed", "value": 2.0}},
            "pitch_kd": {"path": "nodes.adcs.gains.pitch.kd_nms_per_rad",
                         "scale": {"dist": "uniform", "low": 0.9, "high": 1.1}}}
    spec = write_spec(tmp_path, cases=96, dispersions=disp, batch_cases=2)
    cmd = [sys.executable, "-m", "marsis_sim.cli", "campaign", "run", str(spec), "--quiet", "--workers", "1"]
    ref = tmp_path / "ref"
    subprocess.run(cmd + ["--out", str(ref)], check=True, cwd=ROOT, capture_output=True, timeout=300)
    out = tmp_path / "cut"
    import random
    rnd = random.Random(7)
    cuts = 0
    for i in range(6):
        args = cmd + ["--out", str(out)] + (["--resume"] if out.exists() else [])
        p = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        n0 = len(list((out / "results").glob("batch_*.parquet"))) if out.exists() else 0
        t0 = time.monotonic()         # wait for a new batch, then stop at a random instant after it
        while (not out.exists() or len(list((out / "results").glob("batch_*.parquet"))) <= n0) \
                and p.poll() is None and time.monotonic() - t0 < 60:
            time.sleep(0.01)
        time.sleep(rnd.uniform(0.0, 0.05))
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
        assert p.returncode in (0, 130), err
        assert "Traceback" not in err, err
        cuts += p.returncode == 130
    assert cuts >= 4
    subprocess.run(cmd + ["--out", str(out), "--resume"], check=True, cwd=ROOT, capture_output=True, timeout=300)
    from test_campaign_run import rows, same_rows
    same_rows(rows(ref), rows(out))
    recs = _batches(out)
    assert recs == _files(out)
    assert sorted(c for cs in recs.values() for c in cs) == list(range(96))     # each case once
    assert sorted(c for cs in _batches(ref).values() for c in cs) == list(range(96))
