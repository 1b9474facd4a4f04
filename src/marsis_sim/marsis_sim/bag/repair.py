"""Recover a bag whose recorder died before closing it (no MCAP footer, no metadata.yaml).

The MCAP file is read as a stream, record by record, up to the first incomplete one; every
complete message, and the run's record, is written again into a proper bag (summary,
footer, metadata.yaml) beside it. Only once that bag is whole does it take the bag's place,
the damaged file kept beside it as ``<name>_0.mcap.damaged``: a recovery that fails (a full
disk) leaves the original as it was, and it stays readable as it is. Only the chunk that was
being filled when the process died is lost.
"""
from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader

from .. import yamlio
from . import run_record
from .reader import BagError
from .writer import RESERVE_NAME, BagWriter

WORK = ".recovering"


def needs_repair(bag_dir: str | Path) -> bool:
    d = Path(bag_dir)
    return (d / f"{d.name}_0.mcap").is_file() and not (d / "metadata.yaml").is_file()


def repair(bag_dir: str | Path) -> int:
    """Rewrite the bag in ``bag_dir`` from its readable records; returns the message count.
    BagError (the original untouched) when the recovered bag cannot be written."""
    d = Path(bag_dir)
    src = d / f"{d.name}_0.mcap"
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    messages: list[Message] = []
    run: dict = {}
    with open(src, "rb") as f:
        try:
            for rec in StreamReader(f).records:
                if isinstance(rec, Schema):
                    schemas[rec.id] = rec
                elif isinstance(rec, Channel):
                    channels[rec.id] = rec
                elif isinstance(rec, Message):
                    messages.append(rec)
                elif isinstance(rec, Metadata) and rec.name == "marsis_run":
                    run = json.loads(rec.metadata.get("json", "{}"))
        except Exception:   # the truncated tail: everything before it is kept
            pass
    told = run_record.read_end(d / "launch" / run_record.END_FILE)   # the launcher's word, if any
    note = "the recorder did not close the bag (recovered; its last chunk is lost)"
    if told:
        run.update(told)
        run["end_detail"] = f"{run['end_detail']}; {note}" if run.get("end_detail") else note
    elif run.get("end") is None:
        run.update(end="unknown", end_detail=note)
    progress = next((cid for cid, ch in channels.items() if ch.topic == run.get("progress_topic")), None)
    if progress is not None:
        run["recorded_steps"] = max(sum(1 for m in messages if m.channel_id == progress) - 1, 0)
    work = d / WORK / d.name
    shutil.rmtree(d / WORK, ignore_errors=True)
    (d / RESERVE_NAME).unlink(missing_ok=True)          # the dead recorder's reserve: room to recover in
    try:
        w = BagWriter(work, run=run)
        for ch in channels.values():
            qos = yamlio.load(ch.metadata.get("offered_qos_profiles", "")) or []
            w.add_topic(ch.topic, schemas[ch.schema_id].name, qos)
        for m in messages:
            ch = channels.get(m.channel_id)
            if ch is not None:
                w.write(ch.topic, m.data, m.log_time, m.publish_time)
        w.close()
        if w.no_room is not None:
            raise w.no_room
    except OSError as exc:
        shutil.rmtree(d / WORK, ignore_errors=True)
        raise BagError(f"{d}: the bag could not be recovered in place ({exc.strerror or exc}); it is left as "
                       f"the recorder wrote it, and marsis reads it as it is") from None
    os.replace(src, src.with_name(src.name + ".damaged"))
    os.replace(work / src.name, src)
    os.replace(work / "metadata.yaml", d / "metadata.yaml")
    shutil.rmtree(d / WORK, ignore_errors=True)
    return len(messages)
