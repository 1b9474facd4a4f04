"""Reading rosbag2 MCAP bags back into Python messages (no ROS imports needed)."""
from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import yaml

from .. import yamlio


class BagError(ValueError):
    """A bag that cannot be read, said in one line."""


def mcap_path(bag: str | Path) -> Path:
    """The MCAP file of a bag: a bare ``.mcap`` file, or a bag directory (its
    ``metadata.yaml``'s file, or its only ``.mcap`` when the metadata is missing)."""
    p = Path(bag)
    if p.is_file():
        if p.suffix != ".mcap":
            raise BagError(f"{p}: not a bag (give a bag directory or a .mcap file)")
        return p
    if not p.is_dir():
        raise BagError(f"{p}: no such bag (give a bag directory or a .mcap file)")
    if (p / "metadata.yaml").is_file():
        f = p / metadata(p)["relative_file_paths"][0]
        if not f.is_file():
            raise BagError(f"{p}: metadata.yaml names {f.name}, which is missing")
        return f
    files = sorted(p.glob("*.mcap"))
    if len(files) != 1:
        raise BagError(f"{p}: no metadata.yaml and {len(files)} .mcap files (not a bag directory)")
    return files[0]


def metadata(bag_dir: str | Path) -> dict:
    f = Path(bag_dir) / "metadata.yaml"
    try:
        return yamlio.load(f.read_text())["rosbag2_bagfile_information"]
    except (OSError, KeyError, TypeError, yaml.YAMLError) as exc:
        raise BagError(f"{f}: not a rosbag2 metadata file ({exc.__class__.__name__})") from None


def raw_messages(bag_dir: str | Path, topics=None):
    """Yield ``(topic, log_time_ns, cdr_bytes)`` in file order."""
    from mcap.reader import make_reader
    with open(mcap_path(bag_dir), "rb") as f:
        for _schema, channel, message in make_reader(f).iter_messages(topics=topics, log_time_order=False):
            yield channel.topic, message.log_time, message.data


def decoded(bag_dir: str | Path, topics=None) -> dict[str, list]:
    """All messages of ``topics`` (default: all), decoded from their stored schema."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    out: dict[str, list] = defaultdict(list)
    with open(mcap_path(bag_dir), "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _s, channel, _m, msg in reader.iter_decoded_messages(topics=topics, log_time_order=False):
            out[channel.topic].append(msg)
    return dict(out)


def channels(bag_dir: str | Path) -> dict[str, dict]:
    """Per topic: schema name and encoding, message encoding, channel metadata."""
    from mcap.reader import make_reader
    with open(mcap_path(bag_dir), "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        header = reader.get_header()
    out = {}
    for ch in summary.channels.values():
        sc = summary.schemas[ch.schema_id]
        out[ch.topic] = {"schema_name": sc.name, "schema_encoding": sc.encoding,
                         "schema_text": sc.data.decode(), "message_encoding": ch.message_encoding,
                         "metadata": dict(ch.metadata), "profile": header.profile,
                         "count": summary.statistics.channel_message_counts.get(ch.id, 0)}
    return out
