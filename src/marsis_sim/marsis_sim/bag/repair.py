"""Recover a bag whose recorder died before closing it (no MCAP footer, no metadata.yaml).

The MCAP file is read as a stream, record by record, up to the first incomplete one; every
complete message is written again into a proper bag (summary, footer, metadata.yaml) and the
damaged file is kept beside it as ``<name>_0.mcap.damaged``. Only the chunk that was being
filled when the process died is lost.
"""
from __future__ import annotations

from pathlib import Path

import yaml
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader

from .writer import BagWriter


def needs_repair(bag_dir: str | Path) -> bool:
    d = Path(bag_dir)
    return (d / f"{d.name}_0.mcap").is_file() and not (d / "metadata.yaml").is_file()


def repair(bag_dir: str | Path) -> int:
    """Rewrite the bag in ``bag_dir`` from its readable records; returns the message count."""
    d = Path(bag_dir)
    src = d / f"{d.name}_0.mcap"
    damaged = src.with_name(src.name + ".damaged")
    src.rename(damaged)
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    messages: list[Message] = []
    with open(damaged, "rb") as f:
        try:
            for rec in StreamReader(f).records:
                if isinstance(rec, Schema):
                    schemas[rec.id] = rec
                elif isinstance(rec, Channel):
                    channels[rec.id] = rec
                elif isinstance(rec, Message):
                    messages.append(rec)
        except Exception:   # the truncated tail: everything before it is kept
            pass
    w = BagWriter(d)
    for ch in channels.values():
        qos = yaml.safe_load(ch.metadata.get("offered_qos_profiles", "")) or []
        w.add_topic(ch.topic, schemas[ch.schema_id].name, qos)
    for m in messages:
        ch = channels.get(m.channel_id)
        if ch is not None:
            w.write(ch.topic, m.data, m.log_time, m.publish_time)
    w.close()
    return len(messages)
