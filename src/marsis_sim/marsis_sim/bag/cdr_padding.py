"""The alignment padding of a CDR payload set to zero (no ROS imports).

rclpy's serialiser (Fast CDR) skips the bytes it aligns past without writing them, so a
message's padding holds whatever the buffer held before: two processes that publish the same
message publish different bytes. A lock-step run is deterministic to the bit, so its bags
should be too. :func:`zero_padding` walks a payload by the message's ``ros2msg`` schema (the
rules of :mod:`.cdr`'s decoder: XCDR1, alignment counted from the end of the 4-byte
encapsulation header, a sequence's elements aligned only when it is not empty) and returns it
with every byte that no field holds set to zero; the fields' bytes are unchanged, so the
message decodes to the same values.
"""
from __future__ import annotations

import struct

from .cdr import _PRIM, Field, SchemaError, parse_schema


def padding_mask(buf: bytes, root: str, types: dict[str, list[Field]]) -> bytearray:
    """1 for every byte of ``buf`` a field (or the header) holds, 0 for padding and any tail."""
    if len(buf) < 4:
        raise SchemaError("a CDR payload has a 4-byte header")
    little = bool(buf[1] & 1)
    u32 = struct.Struct("<I" if little else ">I")
    mask = bytearray(len(buf))
    mask[0:4] = b"\x01\x01\x01\x01"
    o = 4

    def align(a: int) -> None:
        nonlocal o
        o += (4 - o) & (a - 1)

    def take(n: int) -> None:
        nonlocal o
        if o + n > len(buf):
            raise SchemaError(f"the payload ends at byte {len(buf)}, a field needs {o + n}")
        mask[o:o + n] = b"\x01" * n
        o += n

    def length() -> int:
        align(4)
        n = u32.unpack_from(buf, o)[0]
        take(4)
        return n

    def one(typ: str) -> None:
        if typ in _PRIM:
            size = _PRIM[typ][1]
            align(size)
            take(size)
        elif typ in ("string", "wstring"):
            n = length()
            take(n * (4 if typ == "wstring" else 1))
        else:
            if typ not in types:
                raise SchemaError(f"no definition of {typ} in the schema")
            for f in types[typ]:
                field(f)

    def field(f: Field) -> None:
        if f.array == "":
            one(f.type)
            return
        n = f.length if f.array == "fixed" else length()
        for _ in range(n):
            one(f.type)

    one(root)
    return mask


def zero_padding(buf: bytes, root: str, types: dict[str, list[Field]]) -> bytes:
    """``buf`` with its padding (and any bytes past the message) zeroed."""
    mask = padding_mask(buf, root, types)
    return bytes(b if m else 0 for b, m in zip(buf, mask))


class PaddingZeroer:
    """:func:`zero_padding` for one message type, its schema parsed once (from the installed
    interface definitions, as the bag writer stores them)."""

    def __init__(self, type_name: str):
        from .msgdefs import schema_for
        _encoding, text = schema_for(type_name)
        from .cdr import _norm
        self.root = _norm(type_name, "")
        self.types = parse_schema(self.root, text)

    def __call__(self, buf: bytes) -> bytes:
        return zero_padding(buf, self.root, self.types)
