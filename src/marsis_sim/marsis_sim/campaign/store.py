"""A campaign's results on disk, and their resume (no ROS imports).

    DIR/manifest.jsonl        one JSON object a line: the campaign (spec, its digest, the
                              code's version and source hash, the seed, tier, sampling,
                              cases), then each finished batch (its file and case ids)
    DIR/results/batch_*.parquet   the rows of a finished batch (pyarrow), written atomically
    DIR/spec.yaml             the spec as it was run

One row per case: ``case``, ``status`` (ok | error | timeout | crashed), ``reason``, ``passed``,
``wall_s``, ``draw.<dimension>``, ``applied.<dispersion>.<path>`` (as the model applied it),
``m.<metric path>`` (the metrics of ``marsis analyze BAG --requirements <the spec's requirements>``:
the requirements set the settling band and hold, so without the option a few differ; NaN when
not evaluable),
``req.<requirement>.passed|measured|limit|margin|sense|unit``, ``metrics_json`` (the full metrics)
and ``time.prep_s|step_s|analysis_s`` (in process: where the case's wall time went; its share
of its batch's stepping).
"""
from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import subprocess
from pathlib import Path

from ..params import ParameterError

MANIFEST = "manifest.jsonl"
RESULTS = "results"


def code_identity() -> dict:
    """The code a campaign ran: the packages' version, the repository's commit, and a hash
    of every source file of the simulator and the flight software (what decides a row)."""
    import marsis_sim
    h = hashlib.sha256()
    roots = [Path(marsis_sim.__file__).resolve().parent]
    try:
        import marsis_adcs
        roots.append(Path(marsis_adcs.__file__).resolve().parent)
    except ImportError:
        pass
    for root in roots:
        for f in sorted(root.rglob("*.py")) + sorted(root.rglob("*.c")):
            h.update(f.relative_to(root.parent).as_posix().encode())
            h.update(f.read_bytes())
    from ..workspace import root as ws_root
    try:
        commit = subprocess.run(["git", "-C", str(ws_root()), "rev-parse", "HEAD"], capture_output=True,
                                text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        commit = ""
    return {"version": marsis_sim.__version__, "commit": commit, "source": h.hexdigest()[:20]}


def header(spec, total: int) -> dict:
    return {"event": "campaign", "name": spec.name, "spec": str(spec.path), "digest": spec.digest(),
            "identity": spec.identity(),
            "code": code_identity(), "seed": spec.seed, "tier": spec.tier, "sampling": spec.sampling,
            "cases": total, "started": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")}


def read_manifest(d: Path) -> list[dict]:
    f = Path(d) / MANIFEST
    if not f.is_file():
        return []
    out = []
    for line in f.read_text().splitlines():
        try:
            out.append(json.loads(line))
        except ValueError:
            pass                      # a line cut by a killed coordinator
    return out


def append(d: Path, record: dict) -> None:
    """One record, on a line of its own: a line cut by a killed coordinator is ended first, so
    that it never swallows the record after it."""
    path = Path(d) / MANIFEST
    with open(path, "a+b") as fh:
        fh.seek(0, os.SEEK_END)
        cut = False
        if fh.tell() > 0:
            fh.seek(-1, os.SEEK_END)
            cut = fh.read(1) != b"\n"
        fh.seek(0, os.SEEK_END)
        fh.write((b"\n" if cut else b"") + (json.dumps(record) + "\n").encode())
        fh.flush()
        os.fsync(fh.fileno())


def batch_record(f: Path) -> dict | None:
    """The manifest record of a batch file, from the file itself (None if it is not readable)."""
    import pyarrow.parquet as pq
    try:
        t = pq.read_table(f, columns=["case", "status"])
    except Exception:
        return None
    return {"event": "batch", "file": f.name, "cases": [int(c) for c in t.column("case").to_pylist()],
            "failed": sum(1 for st in t.column("status").to_pylist() if st != "ok")}


def reconcile(d: Path) -> list[dict]:
    """Give every finished batch file its manifest record: a coordinator stopped between a
    batch's rename and its record leaves the file, whose own rows say what the record says.
    The manifest's batch records are then the files', each once; returns those it added."""
    d = Path(d)
    recorded = {r.get("file") for r in read_manifest(d) if r.get("event") == "batch"}
    added = []
    for f in sorted((d / RESULTS).glob("batch_*.parquet")):
        if f.name not in recorded and (rec := batch_record(f)) is not None:
            append(d, rec)
            added.append(rec)
    return added


def batch_records(d: Path) -> list[dict]:
    """The manifest's batch records, one per file (the first of a batch recorded twice)."""
    seen, out = set(), []
    for r in read_manifest(Path(d)):
        if r.get("event") == "batch" and r.get("file") not in seen:
            seen.add(r.get("file"))
            out.append(r)
    return out


def check_out(d: Path, resume: bool) -> None:
    """What ``begin`` will refuse about the directory itself, checked before anything starts:
    a path under a regular file, and (without ``resume``) a directory that holds files but no
    campaign (results would mix into it)."""
    d = Path(d)
    for p in (d, *d.parents):
        if p.exists() and not p.is_dir():
            raise ParameterError(f"--out {d}: {p} is a file, not a directory")
        if p.exists():
            break
    if not resume and d.is_dir() and not (d / MANIFEST).exists() and any(d.iterdir()):
        raise ParameterError(f"--out {d}: the directory holds files and no campaign: give a new or empty directory")
    if resume and not (d / MANIFEST).is_file():
        raise ParameterError(f"{d}: no campaign to resume (no {MANIFEST})")


def begin(d: Path, spec, total: int, resume: bool) -> set[int]:
    """Open ``d`` for the campaign: a new one (refused when ``d`` holds another campaign), or
    with ``resume`` the same one again, refused naming what changed; returns the case ids
    already done."""
    d = Path(d)
    head = header(spec, total)
    old = [r for r in read_manifest(d) if r.get("event") == "campaign"]
    if not resume:
        if old or (d / RESULTS).exists():
            raise ParameterError(f"{d} holds a campaign already: resume it with --resume, or give another --out")
        d.mkdir(parents=True, exist_ok=True)
        (d / RESULTS).mkdir(exist_ok=True)
        (d / "spec.yaml").write_text(spec.text)
        append(d, head)
        return set()
    if not old:
        raise ParameterError(f"{d}: no campaign to resume (no {MANIFEST})")
    first = old[0]
    if first.get("digest") != head["digest"]:
        from .spec import identity_changes
        what = identity_changes(first.get("identity", {}), head["identity"]) or ["the spec or a file it names"]
        raise ParameterError(f"{d}: cannot resume: the campaign changed since it began: {'; '.join(what[:6])}")
    if first["code"]["source"] != head["code"]["source"]:
        raise ParameterError(f"{d}: cannot resume: the code changed since the campaign began (source "
                             f"{first['code']['source']} at commit {first['code'].get('commit', '')[:12]}, now "
                             f"{head['code']['source']} at {head['code'].get('commit', '')[:12]})")
    if head["cases"] != first["cases"] and spec.sampling in ("lhs", "saltelli"):
        raise ParameterError(f"{d}: cannot resume with {head['cases']} cases: a {spec.sampling} design of "
                             f"{first['cases']} cases is not the start of one of {head['cases']}")
    reconcile(d)
    append(d, {**head, "event": "resume"})
    return done_cases(d)


def done_cases(d: Path) -> set[int]:
    import pyarrow.parquet as pq
    done: set[int] = set()
    for f in sorted((Path(d) / RESULTS).glob("batch_*.parquet")):
        try:
            done.update(int(c) for c in pq.read_table(f, columns=["case"]).column("case").to_pylist())
        except Exception:         # a file cut mid-write never got its final name; anything else: redo
            continue
    return done


def write_batch(d: Path, index: int, rows: list[dict]) -> Path:
    """The rows of one finished batch, atomically (a killed coordinator leaves no half file),
    then its manifest record; a stop between the two is mended by :func:`reconcile`."""
    import pandas as pd
    f = Path(d) / RESULTS / f"batch_{index:06d}.parquet"
    tmp = f.with_suffix(".parquet.tmp")
    df = pd.DataFrame(rows)
    for c in df.columns:                       # a column mixing numbers and text is stored as text
        if df[c].dtype == object and df[c].map(type).nunique() > 1:
            df[c] = df[c].map(lambda v: None if v is None else str(v))
    df.to_parquet(tmp, index=False)
    os.replace(tmp, f)
    append(d, {"event": "batch", "file": f.name, "cases": [int(r["case"]) for r in rows],
               "failed": sum(1 for r in rows if r.get("status") != "ok")})
    return f


def load(d: str | Path):
    """The rows of a campaign as a pandas DataFrame, one per case, sorted by case id."""
    import pandas as pd
    d = Path(d)
    files = sorted((d / RESULTS).glob("batch_*.parquet"))
    if not files and not (d / MANIFEST).is_file():
        raise ParameterError(f"{d}: not a campaign directory (no {MANIFEST})")
    frames = [pd.read_parquet(f) for f in files]
    if not frames:
        return pd.DataFrame({"case": []})
    df = pd.concat(frames, ignore_index=True)
    return df.drop_duplicates("case", keep="first").sort_values("case").reset_index(drop=True)


def campaign_header(d: str | Path) -> dict:
    heads = [r for r in read_manifest(Path(d)) if r.get("event") == "campaign"]
    if not heads:
        raise ParameterError(f"{d}: not a campaign directory (no {MANIFEST})")
    return heads[0]
