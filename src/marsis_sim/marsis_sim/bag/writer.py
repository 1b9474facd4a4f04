"""A rosbag2 bag directory with one MCAP file, written without rosbag2 (no ROS imports).

Layout as ``ros2 bag record -s mcap`` makes it: ``<dir>/metadata.yaml`` (rosbag2 metadata
version 9) and ``<dir>/<name>_0.mcap`` with profile ``ros2``, schemas of encoding ``ros2msg``
(full dependency text), channels of message encoding ``cdr`` whose metadata holds
``offered_qos_profiles`` (YAML) and ``topic_type_hash``. Messages are the serialized CDR
bytes exactly as received; log and publish times are ROS time [ns]. Chunks of 256 KiB
(zstd) bound what a killed recorder can lose (see :mod:`.repair`).

The run's record (:mod:`.run_record`: what was planned and how the run ended) is the MCAP
``Metadata`` record ``marsis_run`` and ``custom_data.marsis_run`` of ``metadata.yaml``.

A full disk loses no complete message: the file is written record group by record group and
cut back to the last whole one when a write fails, a reserve of :data:`RESERVE_BYTES` kept
beside the bag from the start is then freed, and the bag is closed with what was written
(:class:`NoRoomForBag` says so in one line).
"""
from __future__ import annotations

import errno
import json
import os
from dataclasses import dataclass
from pathlib import Path

from mcap.writer import CompressionType, Writer

from .. import yamlio
from .msgdefs import schema_for, type_hash

INFINITE_NS = 9223372036854775807          # RMW_DURATION_INFINITE
INFINITE = {"sec": 9223372036, "nsec": 854775807}
#: errors that mean "the disk (or the quota, or the file size limit) has no room"
NO_ROOM_ERRNOS = (errno.ENOSPC, errno.EDQUOT, errno.EFBIG)
#: bytes set aside at open and freed when the disk is full, to close the bag with
RESERVE_BYTES = 64 * 1024
RESERVE_NAME = ".marsis_reserve"
MCAP_MAGIC = b"\x89MCAP0\r\n"
_OP_CHUNK, _OP_DATA_END = 0x06, 0x0F


class NoRoomForBag(OSError):
    """The disk holding the bag is full; the bag was closed with every complete message."""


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
    offered_qos: list            # qos_yaml read back (metadata.yaml holds it as a list)
    count: int = 0


class _WholeWrites:
    """The MCAP file, written by whole ``write`` calls (the writer hands over whole records):
    a write that fails is cut off again, so the file always ends on a record boundary.
    ``on_chunk`` is called once a chunk record is on disk."""

    def __init__(self, path: Path, on_chunk):
        self.path = path
        self.fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        self.pos = 0
        self.on_chunk = on_chunk
        self.data_end = False

    def write(self, data) -> int:
        view, start = memoryview(data), self.pos
        try:
            while view:
                n = os.write(self.fd, view)
                view = view[n:]
                self.pos += n
        except OSError:
            os.ftruncate(self.fd, start)
            os.lseek(self.fd, start, os.SEEK_SET)
            self.pos = start
            raise
        first = data[0] if len(data) else None
        if first == _OP_CHUNK:
            self.on_chunk()
        elif first == _OP_DATA_END:
            self.data_end = True
        return len(data)

    def tell(self) -> int:
        return self.pos

    def flush(self) -> None:
        pass

    def close(self) -> None:
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1


def no_room(exc: BaseException) -> bool:
    return isinstance(exc, OSError) and exc.errno in NO_ROOM_ERRNOS


class BagWriter:
    """Write serialized messages into ``bag_dir``; call :meth:`close` to finish the bag.

    ``run``: the run's record (:mod:`.run_record`), written at open and again at close."""

    def __init__(self, bag_dir: str | Path, chunk_size: int = 1 << 18, run: dict | None = None):
        self.dir = Path(bag_dir)
        self.file_name = f"{self.dir.name}_0.mcap"
        if (self.dir / "metadata.yaml").exists() or (self.dir / self.file_name).exists():
            raise FileExistsError(f"bag directory {self.dir} already holds a bag")
        self.dir.mkdir(parents=True, exist_ok=True)
        self.run = dict(run or {})
        self._reserve = self.dir / RESERVE_NAME
        try:
            with open(self._reserve, "wb") as fh:
                os.posix_fallocate(fh.fileno(), 0, RESERVE_BYTES)
        except OSError as exc:
            self._reserve.unlink(missing_ok=True)
            if no_room(exc):
                raise NoRoomForBag(exc.errno, f"no room for the bag: the disk holding {self.dir} has less "
                                              f"than {RESERVE_BYTES // 1024} KiB free") from None
            raise
        self._fh = _WholeWrites(self.dir / self.file_name, self._chunk_written)
        self._w = Writer(self._fh, chunk_size=chunk_size, compression=CompressionType.ZSTD)
        self._schemas: dict[str, int] = {}
        self.topics: dict[str, _Topic] = {}
        self.t_first: int | None = None
        self.t_last: int | None = None
        self._committed: tuple[dict, int | None, int | None] = ({}, None, None)   # what is on disk
        self.closed = False
        self.no_room: NoRoomForBag | None = None
        self._guard(lambda: self._w.start(profile="ros2", library="marsis_sim.bag (rosbag2-compatible)"))
        self._guard(lambda: self._write_metadata_records(self.metadata()))   # at open, again at close

    # ---- writing ----------------------------------------------------------------------------
    def add_topic(self, name: str, type_name: str, offered_qos: list[dict]) -> None:
        if name in self.topics or self.closed:
            return
        if type_name not in self._schemas:
            encoding, text = schema_for(type_name)
            self._schemas[type_name] = self._guard(lambda: self._w.register_schema(
                name=type_name, encoding=encoding, data=text.encode()))
        qos_yaml = yamlio.dump(offered_qos, sort_keys=False, default_flow_style=False) if offered_qos else ""
        h = type_hash(type_name)
        cid = self._guard(lambda: self._w.register_channel(
            topic=name, message_encoding="cdr", schema_id=self._schemas[type_name],
            metadata={"offered_qos_profiles": qos_yaml, "topic_type_hash": h}))
        self.topics[name] = _Topic(name, type_name, cid, qos_yaml, h, yamlio.load(qos_yaml) or [])

    def write(self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int | None = None) -> None:
        """Add one message; :class:`NoRoomForBag` (the bag then closed) when the disk is full."""
        if self.closed:
            raise NoRoomForBag(*self.no_room.args) if self.no_room else ValueError("the bag is closed")
        t = self.topics[topic]
        t.count += 1            # counted before: a chunk it completes is committed with it
        self.t_first = log_time_ns if self.t_first is None else min(self.t_first, log_time_ns)
        self.t_last = log_time_ns if self.t_last is None else max(self.t_last, log_time_ns)
        self._guard(lambda: self._w.add_message(
            channel_id=t.channel_id, log_time=log_time_ns, data=data,
            publish_time=log_time_ns if publish_time_ns is None else publish_time_ns, sequence=t.count - 1))

    def _chunk_written(self) -> None:
        self._committed = ({n: t.count for n, t in self.topics.items()}, self.t_first, self.t_last)

    def _guard(self, fn):
        """Run one writer call; on a full disk close the bag with what is on disk and raise
        :class:`NoRoomForBag`."""
        try:
            return fn()
        except OSError as exc:
            if not no_room(exc):
                raise
            self._close_without_room(exc)
            raise self.no_room from None

    # ---- closing ----------------------------------------------------------------------------
    def _write_metadata_records(self, meta: dict) -> None:
        """The MCAP ``Metadata`` records: ``rosbag2`` as rosbag2's MCAP plugin writes it (right
        after opening and again before closing; readers take the last: the distro and the
        bag's metadata serialized as metadata.yaml holds it, so that a bare .mcap is
        self-contained), and ``marsis_run``, the run's record."""
        self._w.add_metadata("rosbag2", {"ROS_DISTRO": "jazzy",
                                         "serialized_metadata": yamlio.dump(meta, sort_keys=False)})
        self._w.add_metadata("marsis_run", {"json": json.dumps(self.run, sort_keys=True)})

    def close(self) -> Path:
        """Finish the MCAP file and write ``metadata.yaml``; returns the bag directory."""
        if self.closed:
            return self.dir
        self._reserve.unlink(missing_ok=True)      # room to close in, whatever else fills the disk
        self._guard(lambda: (self._write_metadata_records(self.metadata()), self._w.finish()))
        self._fh.close()
        self.closed = True
        self._write_metadata_yaml()
        return self.dir

    def _write_metadata_yaml(self) -> None:
        tmp = self.dir / ".metadata.yaml.tmp"
        try:
            tmp.write_text(yamlio.dump(self.metadata(), sort_keys=False))
            os.replace(tmp, self.dir / "metadata.yaml")
        except OSError:
            tmp.unlink(missing_ok=True)
            raise

    def _close_without_room(self, exc: OSError) -> None:
        """The disk is full: keep what is on disk (the file ends on a record boundary), free the
        reserve, and end the file there with the run's record, a data end and a footer (no
        summary: readers scan it), then metadata.yaml. Messages not yet in a written chunk
        are lost; the counts are those of the file."""
        counts, self.t_first, self.t_last = self._committed
        for name, t in self.topics.items():
            t.count = counts.get(name, 0)
        self.closed = True
        self._reserve.unlink(missing_ok=True)
        self.run["end"] = "disk_full"
        self.run["end_detail"] = f"no room on the disk holding {self.dir} ({os.strerror(exc.errno)})"
        from mcap.data_stream import RecordBuilder
        from mcap.records import DataEnd, Footer, Metadata
        b = RecordBuilder()
        if not self._fh.data_end:
            meta = self.metadata()
            Metadata(name="rosbag2", metadata={"ROS_DISTRO": "jazzy",
                                               "serialized_metadata": yamlio.dump(meta, sort_keys=False)}).write(b)
            Metadata(name="marsis_run", metadata={"json": json.dumps(self.run, sort_keys=True)}).write(b)
            DataEnd(0).write(b)
        Footer(0, 0, 0).write(b)
        kept = sum(counts.values())
        try:
            self._fh.write(b.end() + MCAP_MAGIC)
            how = "closed"
        except OSError:
            how = "left without its footer (no room even for that; marsis reads it as it is)"
        finally:
            self._fh.close()
        try:
            self._write_metadata_yaml()
        except OSError:
            how += ", and without metadata.yaml"
        self.no_room = NoRoomForBag(exc.errno, f"no room for the bag: the disk holding {self.dir} is full "
                                               f"({os.strerror(exc.errno)}); the bag was {how} with the "
                                               f"{kept} complete messages written before")

    def metadata(self) -> dict:
        """The rosbag2 (version 9) metadata of what is written so far."""
        start = self.t_first or 0
        duration = (self.t_last or 0) - start
        total = sum(t.count for t in self.topics.values())
        topics = [{"topic_metadata": {"name": t.name, "type": t.type, "serialization_format": "cdr",
                                      "offered_qos_profiles": t.offered_qos,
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
            "custom_data": {"marsis_run": json.dumps(self.run, sort_keys=True)} if self.run else {},
            "ros_distro": "jazzy"}}
        return meta
