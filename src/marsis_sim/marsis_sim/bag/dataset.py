"""A recorded bag as numpy arrays: the Python API of bag analysis (no ROS imports).

    >>> from marsis_sim.bag.dataset import open_bag
    >>> bag = open_bag("bags/paper_closed_loop_flex_2pct")      # a bag directory or a bare .mcap
    >>> att = bag["/marsis/attitude"]
    >>> att.t, att.step, att["pitch_rad"], att["q_lvlh_to_body.w"]

Messages are decoded from the schemas stored in the bag (a bag from another machine, or with
types this machine lacks, decodes the same). A bag cut short (a recorder killed, a file
truncated) opens with everything complete up to the cut; :attr:`Bag.damage` says what was lost.
Nothing is written: recovering a bag in place is :mod:`.repair`'s job.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from .. import yamlio
from . import run_record
from .cdr import SchemaError, columns, compile_decoder
from .mcap_scan import scan
from .reader import BagError, mcap_path


@dataclass
class TopicInfo:
    name: str
    type: str
    count: int
    serialization_format: str
    offered_qos: list                 # offered QoS profiles as recorded (list of dicts)
    schema_encoding: str
    type_hash: str


@dataclass
class TopicData:
    """One topic's messages as columns (one row per message, in recorded order).

    ``log_time_ns`` is the recorder's receive time (ROS time) and ``stamp_ns`` the header
    stamp when the type has one (else the log time); ``t`` is ``stamp_ns`` in seconds since
    the bag's start, and ``step`` the lock-step index for types that carry one."""

    name: str
    type: str
    log_time_ns: np.ndarray
    publish_time_ns: np.ndarray
    sequence: np.ndarray
    fields: dict = field(repr=False)
    start_ns: int = 0

    def __len__(self) -> int:
        return self.log_time_ns.size

    def __getitem__(self, path: str) -> np.ndarray:
        try:
            return self.fields[path]
        except KeyError:
            raise BagError(f"{self.name} has no field {path!r} (fields: {', '.join(self.fields)})") from None

    def __contains__(self, path: str) -> bool:
        return path in self.fields

    @property
    def stamp_ns(self) -> np.ndarray:
        if "header.stamp.sec" in self.fields:
            return self.fields["header.stamp.sec"].astype(np.int64) * 1_000_000_000 + \
                self.fields["header.stamp.nanosec"].astype(np.int64)
        return self.log_time_ns.astype(np.int64)

    @property
    def t(self) -> np.ndarray:
        """Seconds since the bag's start [s] (header stamp, else log time): whole nanoseconds
        divided by 1e9, so that a step's time is its exact decimal (0.1, not 0.10000000000000142)."""
        return (self.stamp_ns - self.start_ns) / 1e9

    @property
    def step(self) -> np.ndarray:
        return self["step"].astype(np.int64)

    def vector(self, path: str) -> np.ndarray:
        """A ``geometry_msgs/Vector3`` or ``Quaternion`` field as an (n, 3) or (n, 4) array."""
        keys = [k for k in ("x", "y", "z", "w") if f"{path}.{k}" in self.fields]
        if not keys:
            raise BagError(f"{self.name} has no vector field {path!r}")
        return np.stack([self.fields[f"{path}.{k}"] for k in keys], axis=-1)


class Bag:
    """A rosbag2 MCAP bag, read once at open."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.file = mcap_path(self.path)
        try:
            buf = self.file.read_bytes()
        except OSError as exc:
            raise BagError(f"{self.file}: cannot read it ({exc.strerror})") from None
        self._scan = s = scan(buf)
        if not s.channels and s.damage:
            raise BagError(f"{self.file}: {s.damage}")
        self.size_bytes = len(buf)
        self.closed = s.closed
        self.damage = s.damage
        self.profile = s.profile
        self.metadata_records = s.metadata
        self._decoders: dict[int, object] = {}
        self._cache: dict[str, TopicData] = {}
        self.start_ns = _start_ns(s.log_time.values(), _first_clock_ns(s))
        self.end_ns = int(max((max(ts) for ts in s.log_time.values()), default=0))
        self.message_count = len(s.order)
        self.topics: dict[str, TopicInfo] = {}
        self._cid: dict[str, int] = {}
        for cid, ch in s.channels.items():
            sc = s.schemas.get(ch.schema_id)
            qos = yamlio.load(ch.metadata.get("offered_qos_profiles", "") or "[]") or []
            self.topics[ch.topic] = TopicInfo(ch.topic, sc.name if sc else "", len(s.data.get(cid, [])),
                                              ch.message_encoding, qos, sc.encoding if sc else "",
                                              ch.metadata.get("topic_type_hash", ""))
            self._cid[ch.topic] = cid

    @property
    def attitude_topic(self) -> str:
        """The truth attitude: ``/marsis/truth/attitude`` in a run with faults (where
        ``/marsis/attitude`` is what the controller saw), else ``/marsis/attitude``."""
        t = self.topics.get("/marsis/truth/attitude")
        return t.name if t is not None and t.count else "/marsis/attitude"

    @property
    def duration_s(self) -> float:
        return (self.end_ns - self.start_ns) / 1e9

    @property
    def run(self) -> dict:
        """The run's record (:mod:`.run_record`: the plan and how the run ended), ``{}`` for a
        bag recorded without one."""
        rec = run_record.read(self.metadata_records)
        if "end" not in rec:                      # (the plan alone: the end is beside it, if anywhere)
            beside = self._run_beside()
            rec = beside if "end" in beside else rec
        return rec

    def _run_beside(self) -> dict:
        """The record ``metadata.yaml`` beside the MCAP keeps (``custom_data``): what is left when
        the file itself had no room for it (a recorder stopped by its file size limit)."""
        f = (self.path if self.path.is_dir() else self.path.parent) / "metadata.yaml"
        try:
            info = yamlio.load(f.read_text())["rosbag2_bagfile_information"]
            files = [x.get("path") for x in info.get("files") or []]
            if self.file.name not in files:          # another bag's
                return {}
            return run_record.read({"marsis_run": {"json": (info.get("custom_data") or {}).get("marsis_run", "{}")}})
        except (OSError, KeyError, TypeError, AttributeError, yaml.YAMLError):
            return {}

    def __contains__(self, topic: str) -> bool:
        return topic in self.topics

    def __getitem__(self, topic: str) -> TopicData:
        return self.topic(topic)

    def topic(self, name: str) -> TopicData:
        """The decoded columns of ``name`` (decoded on first use, then cached)."""
        if name in self._cache:
            return self._cache[name]
        if name not in self._cid:
            raise BagError(f"{self.path}: no topic {name} (topics: {', '.join(sorted(self.topics)) or 'none'})")
        cid = self._cid[name]
        s = self._scan
        ch = s.channels[cid]
        sc = s.schemas.get(ch.schema_id)
        if ch.message_encoding != "cdr" or sc is None or sc.encoding != "ros2msg":
            raise BagError(f"{self.path}: {name} cannot be decoded (message encoding {ch.message_encoding!r}, "
                           f"schema encoding {sc.encoding if sc else 'none'!r}; ros2msg + cdr needed)")
        try:
            dec = self._decoders.get(ch.schema_id) or compile_decoder(sc.name, sc.data.decode())
            self._decoders[ch.schema_id] = dec
            cols = columns(dec, s.data.get(cid, []))
        except SchemaError as exc:
            raise BagError(f"{self.path}: {name}: {exc}") from None
        td = TopicData(name, sc.name, np.array(s.log_time.get(cid, []), dtype=np.int64),
                       np.array(s.publish_time.get(cid, []), dtype=np.int64),
                       np.array(s.sequence.get(cid, []), dtype=np.int64), cols, self.start_ns)
        self._cache[name] = td
        return td

    def raw(self, name: str) -> tuple[np.ndarray, list[bytes]]:
        """Log times [ns] and serialized CDR payloads of ``name``, as recorded."""
        cid = self._cid[name]
        return np.array(self._scan.log_time.get(cid, []), dtype=np.int64), self._scan.data.get(cid, [])

    def messages(self):
        """Every message in file order: ``(topic, log_time_ns, publish_time_ns, cdr_bytes)``."""
        s = self._scan
        idx = {cid: 0 for cid in s.data}
        names = {cid: ch.topic for cid, ch in s.channels.items()}
        for cid in s.order:
            i = idx[cid]
            idx[cid] = i + 1
            yield names[cid], s.log_time[cid][i], s.publish_time[cid][i], s.data[cid][i]


UNSET_BEFORE_NS = 10**17       # 1973: a zero log time beside later ones than this is "no clock yet"


def _start_ns(log_times, first_clock_ns: int | None = None) -> int:
    """The bag's start [ns]: its earliest log time, except that a sim-time recorder logs what
    arrives before the first /clock at time 0 (ROS time unset); in a bag whose other times
    are epoch-based (after 1973), those zeros are not its start: then the first recorded
    ``/clock`` tick is (the simulation's start), or else the earliest later log time (a
    recorder that lagged behind on a loaded machine may have set its clock only seconds of
    simulation in)."""
    lows = [min(ts) for ts in log_times if ts]
    if not lows:
        return 0
    later = [min((t for t in ts if t > 0), default=None) for ts in log_times if ts]
    later = [t for t in later if t is not None]
    if min(lows) == 0 and later and min(later) > UNSET_BEFORE_NS:
        if first_clock_ns is not None and UNSET_BEFORE_NS < first_clock_ns < min(later):
            return int(first_clock_ns)
        return int(min(later))
    return int(min(lows))


def _first_clock_ns(s) -> int | None:
    """The time [ns] in the first recorded ``/clock`` message (rosgraph_msgs/Clock: a
    builtin_interfaces/Time, int32 sec and uint32 nanosec, after the 4-byte CDR header), or
    None."""
    import struct
    cid = next((c for c, ch in s.channels.items() if ch.topic == "/clock"), None)
    msgs = s.data.get(cid) if cid is not None else None
    if not msgs or len(msgs[0]) < 12:
        return None
    endian = "<" if msgs[0][1] & 1 else ">"
    sec, nsec = struct.unpack_from(endian + "iI", msgs[0], 4)
    return sec * 1_000_000_000 + nsec


def open_bag(path: str | Path) -> Bag:
    """Open a bag directory or a bare ``.mcap`` (also an unclosed or truncated one)."""
    return Bag(path)
