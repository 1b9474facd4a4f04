"""A rosbag2 bag directory with one MCAP file, written without rosbag2 (no ROS imports).

Layout as ``ros2 bag record -s mcap`` makes it: ``<dir>/metadata.yaml`` (rosbag2 metadata
version 9) and ``<dir>/<name>_0.mcap`` with profile ``ros2``, schemas of encoding ``ros2msg``
(full dependency text), channels of message encoding ``cdr`` whose metadata holds
``offered_qos_profiles`` (YAML) and ``topic_type_hash``. Messages are the serialized CDR
bytes exactly as received; log and publish times are ROS time [ns]. Chunks of 256 KiB
(zstd) bound what a killed recorder can lose (see :mod:`.repair`).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import yaml
from mcap.writer import CompressionType, Writer

from .msgdefs import schema_for, type_hash

INFINITE_NS = 9223372036854775807          # RMW_DURATION_INFINITE
INFINITE = {"sec": 9223372036, "nsec": 854775807}


def duration_dict(ns: int | None) -> dict:
    """A QoS duration as rosbag2 writes it: ``{sec, nsec}``; infinite is RMW's INT64_MAX ns."""
    if ns is None or ns >= INFINITE_NS or ns < 0:
        return dict(INFINITE)
    return {"sec": int(ns // 1_000_000_000), "nsec": int(ns % 1_000_000_000)}


def qos_dict(history: str, depth: int, reliability: str, durability: str,
             liveliness: str = "automatic", deadline_ns: int | None = None, lifespan_ns: int | None = None,
             lease_ns: int | None = None) -> dict:
    """One offered QoS profile as rosbag2 version 9 writes it (string policies, durations as
    ``{sec, nsec}``), from the values a discovered publisher offers."""
    return {"history": history, "depth": int(depth), "reliability": reliability,
            "durability": durability, "deadline": duration_dict(deadline_ns), "lifespan": duration_dict(lifespan_ns),
            "liveliness": liveliness, "liveliness_lease_duration": duration_dict(lease_ns),
            "avoid_ros_namespace_conventions": False}


@dataclass
class _Topic:
    name: str
    type: str
    channel_id: int
    qos_yaml: str
    type_hash: str
    count: int = 0


class BagWriter:
    """Write serialized messages into ``bag_dir``; call :meth:`close` to finish the bag."""

    def __init__(self, bag_dir: str | Path, chunk_size: int = 1 << 18):
        self.dir = Path(bag_dir)
        self.file_name = f"{self.dir.name}_0.mcap"
        if (self.dir / "metadata.yaml").exists() or (self.dir / self.file_name).exists():
            raise FileExistsError(f"bag directory {self.dir} already holds a bag")
        self.dir.mkdir(parents=True, exist_ok=True)
        self._fh = open(self.dir / self.file_name, "wb")
        self._w = Writer(self._fh, chunk_size=chunk_size, compression=CompressionType.ZSTD)
        self._w.start(profile="ros2", library="marsis_sim.bag (rosbag2-compatible)")
        self._schemas: dict[str, int] = {}
        self.topics: dict[str, _Topic] = {}
        self.t_first: int | None = None
        self.t_last: int | None = None
        self.closed = False
        self._write_metadata_record(self.metadata())   # at open, and again at close (the last wins)

    def add_topic(self, name: str, type_name: str, offered_qos: list[dict]) -> None:
        if name in self.topics:
            return
        if type_name not in self._schemas:
            encoding, text = schema_for(type_name)
            self._schemas[type_name] = self._w.register_schema(name=type_name, encoding=encoding,
                                                               data=text.encode())
        qos_yaml = yaml.safe_dump(offered_qos, sort_keys=False, default_flow_style=False) if offered_qos else ""
        h = type_hash(type_name)
        cid = self._w.register_channel(topic=name, message_encoding="cdr",
                                       schema_id=self._schemas[type_name],
                                       metadata={"offered_qos_profiles": qos_yaml, "topic_type_hash": h})
        self.topics[name] = _Topic(name, type_name, cid, qos_yaml, h)

    def write(self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int | None = None) -> None:
        t = self.topics[topic]
        self._w.add_message(channel_id=t.channel_id, log_time=log_time_ns, data=data,
                            publish_time=log_time_ns if publish_time_ns is None else publish_time_ns,
                            sequence=t.count)
        t.count += 1
        self.t_first = log_time_ns if self.t_first is None else min(self.t_first, log_time_ns)
        self.t_last = log_time_ns if self.t_last is None else max(self.t_last, log_time_ns)

    def _write_metadata_record(self, meta: dict) -> None:
        """The MCAP ``Metadata`` record named ``rosbag2``, as rosbag2's MCAP plugin writes it
        (right after opening and again before closing; readers take the last): the distro,
        and the bag's metadata serialized as metadata.yaml holds it, so that a bare .mcap is
        self-contained."""
        self._w.add_metadata("rosbag2", {"ROS_DISTRO": "jazzy",
                                         "serialized_metadata": yaml.safe_dump(meta, sort_keys=False)})

    def close(self) -> Path:
        """Finish the MCAP file and write ``metadata.yaml``; returns the bag directory."""
        if self.closed:
            return self.dir
        meta = self.metadata()
        self._write_metadata_record(meta)
        self._w.finish()
        self._fh.close()
        self.closed = True
        (self.dir / "metadata.yaml").write_text(yaml.safe_dump(meta, sort_keys=False))
        return self.dir

    def metadata(self) -> dict:
        """The rosbag2 (version 9) metadata of what is written so far."""
        start = self.t_first or 0
        duration = (self.t_last or 0) - start
        total = sum(t.count for t in self.topics.values())
        topics = [{"topic_metadata": {"name": t.name, "type": t.type, "serialization_format": "cdr",
                                      "offered_qos_profiles": yaml.safe_load(t.qos_yaml) or [],
                                      "type_description_hash": t.type_hash},
                   "message_count": t.count} for t in self.topics.values()]
        meta = {"rosbag2_bagfile_information": {
            "version": 9, "storage_identifier": "mcap",
            "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": total, "topics_with_message_count": topics,
            "compression_format": "", "compression_mode": "",
            "relative_file_paths": [self.file_name],
            "files": [{"path": self.file_name, "starting_time": {"nanoseconds_since_epoch": start},
                       "duration": {"nanoseconds": duration}, "message_count": total}],
            "custom_data": {}, "ros_distro": "jazzy"}}
        return meta
