"""A tolerant, fast scan of an MCAP file's data section (no ROS imports).

Why not only ``mcap.reader``: it stops with an exception at the first damaged record and
cannot say where the file ends, and a chunk cut in the middle is lost whole. This scanner
reads the records in file order (MCAP spec, https://mcap.dev/spec), keeps every complete
message, decompresses what is there of a chunk cut short (zstd and lz4 frames decode block by
block), and reports in one line what it could not read. The tests hold it against
``mcap.reader`` on intact files.
"""
from __future__ import annotations

import struct
from dataclasses import dataclass, field

MAGIC = b"\x89MCAP0\r\n"
OP_HEADER, OP_FOOTER, OP_SCHEMA, OP_CHANNEL, OP_MESSAGE, OP_CHUNK = 0x01, 0x02, 0x03, 0x04, 0x05, 0x06
OP_METADATA, OP_DATA_END = 0x0C, 0x0F

_REC = struct.Struct("<BQ")
_MSG = struct.Struct("<HIQQ")
_U16, _U32, _U64 = struct.Struct("<H"), struct.Struct("<I"), struct.Struct("<Q")


@dataclass
class ScanSchema:
    id: int
    name: str
    encoding: str
    data: bytes


@dataclass
class ScanChannel:
    id: int
    schema_id: int
    topic: str
    message_encoding: str
    metadata: dict


@dataclass
class Scan:
    """What the data section holds, in file order."""

    profile: str = ""
    library: str = ""
    schemas: dict = field(default_factory=dict)       # id -> ScanSchema
    channels: dict = field(default_factory=dict)      # id -> ScanChannel
    metadata: dict = field(default_factory=dict)      # name -> {key: value} (Metadata records)
    # per channel id: log times [ns], publish times [ns], sequences and payloads, in file order
    log_time: dict = field(default_factory=dict)
    publish_time: dict = field(default_factory=dict)
    sequence: dict = field(default_factory=dict)
    data: dict = field(default_factory=dict)
    order: list = field(default_factory=list)         # channel id of each message, in file order
    closed: bool = False                              # footer and trailing magic present
    damage: str = ""                                  # what could not be read ("" when nothing)
    size: int = 0


def _str(b, o):
    n, = _U32.unpack_from(b, o)
    o += 4
    return bytes(b[o:o + n]).decode("utf-8"), o + n


def _map(b, o):
    n, = _U32.unpack_from(b, o)
    o += 4
    end, out = o + n, {}
    while o < end:
        k, o = _str(b, o)
        v, o = _str(b, o)
        out[k] = v
    return out


def _decompress(compression: str, payload: bytes) -> bytes:
    """The records of a chunk; of a cut chunk, what its complete blocks decode to (zstd and
    lz4 frames decode block by block, a truncated frame gives what it holds)."""
    if compression == "":
        return payload
    if compression not in ("zstd", "lz4"):
        raise ValueError(f"chunk compression {compression!r} is not supported (zstd, lz4 or none)")
    try:
        if compression == "zstd":
            import zstandard
            return zstandard.ZstdDecompressor().decompressobj().decompress(payload)
        import lz4.frame
        return lz4.frame.LZ4FrameDecompressor().decompress(payload)
    except Exception as exc:                    # zstandard.ZstdError, lz4's RuntimeError
        raise ValueError(f"a {compression} chunk does not decompress ({exc})") from None


class _Scanner:
    def __init__(self, scan: Scan):
        self.s = scan

    def message(self, b, o, end):
        cid, seq, log, pub = _MSG.unpack_from(b, o)
        s = self.s
        if cid not in s.data:
            s.log_time[cid], s.publish_time[cid], s.sequence[cid], s.data[cid] = [], [], [], []
        s.log_time[cid].append(log)
        s.publish_time[cid].append(pub)
        s.sequence[cid].append(seq)
        s.data[cid].append(bytes(b[o + 22:end]))
        s.order.append(cid)

    def records(self, b, o, end, inside_chunk=False) -> tuple[int, str]:
        """Scan records in ``b[o:end]``; returns where it stopped and why ('' at a clean end,
        'footer' at the footer)."""
        s = self.s
        while o < end:
            if end - o < 9:
                return o, "a record header is cut"
            op, n = _REC.unpack_from(b, o)
            body, rend = o + 9, o + 9 + n
            if rend > end:
                if op == OP_CHUNK and not inside_chunk:
                    return self.cut_chunk(b, body, end), "chunk"
                return o, f"a record (opcode 0x{op:02x}, {n} bytes) is cut after {end - body} bytes"
            if op == OP_MESSAGE:
                self.message(b, body, rend)
            elif op == OP_CHUNK:
                self.chunk(b, body, rend)
            elif op == OP_SCHEMA:
                sid, = _U16.unpack_from(b, body)
                name, p = _str(b, body + 2)
                enc, p = _str(b, p)
                dn, = _U32.unpack_from(b, p)
                s.schemas[sid] = ScanSchema(sid, name, enc, bytes(b[p + 4:p + 4 + dn]))
            elif op == OP_CHANNEL:
                cid, sid = struct.unpack_from("<HH", b, body)
                topic, p = _str(b, body + 4)
                enc, p = _str(b, p)
                s.channels[cid] = ScanChannel(cid, sid, topic, enc, _map(b, p))
            elif op == OP_METADATA:
                name, p = _str(b, body)
                s.metadata[name] = _map(b, p)
            elif op == OP_HEADER:
                s.profile, p = _str(b, body)
                s.library, _ = _str(b, p)
            elif op == OP_FOOTER:
                return rend, "footer"
            o = rend
        return o, ""

    def _chunk_header(self, b, o):
        """(compression, offset of the compressed records, their length); the chunk's start
        and end times, uncompressed size and CRC (28 bytes) are not needed here."""
        comp, p = _str(b, o + 28)
        n, = _U64.unpack_from(b, p)
        return comp, p + 8, n

    def chunk(self, b, o, end):
        comp, p, n = self._chunk_header(b, o)
        raw = _decompress(comp, bytes(b[p:p + n]))
        self.records(raw, 0, len(raw), inside_chunk=True)

    def cut_chunk(self, b, o, end) -> int:
        """A chunk the file ends inside: keep the messages its readable part holds."""
        self.cut_kept = 0
        try:
            comp, p, n = self._chunk_header(b, o)
            raw = _decompress(comp, bytes(b[p:min(p + n, end)]))
        except (struct.error, UnicodeDecodeError, ValueError):   # too short to decode: none of it kept
            return end
        before = len(self.s.order)
        self.records(raw, 0, len(raw), inside_chunk=True)
        self.cut_kept = len(self.s.order) - before
        return end


def scan(buf: bytes) -> Scan:
    """Scan the MCAP file held in ``buf``; never raises on a truncated or damaged tail."""
    s = Scan(size=len(buf))
    if buf[:8] != MAGIC:
        s.damage = "not an MCAP file (no MCAP magic at the start)"
        return s
    sc = _Scanner(s)
    try:
        o, why = sc.records(memoryview(buf), 8, len(buf))
    except (struct.error, UnicodeDecodeError, ValueError, IndexError) as exc:
        s.damage = f"a damaged record ({exc.__class__.__name__}: {exc}); every message before it is kept"
        return s
    if why == "footer":
        s.closed = buf[-8:] == MAGIC
        if not s.closed:
            s.damage = "the file ends inside its summary (no closing magic); every message is kept"
    elif why == "chunk":
        s.damage = (f"the file ends inside a chunk ({len(buf)} bytes): kept the {sc.cut_kept} complete "
                    f"messages of that chunk that could be decompressed, the rest of it is lost")
    elif why:
        s.damage = f"the file ends mid-record at byte {o} of {len(buf)}: {why}; every message before it is kept"
    else:
        s.damage = f"the file ends after {len(buf)} bytes without its footer (the recorder did not close it)"
    return s
