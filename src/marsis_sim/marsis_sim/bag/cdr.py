"""Columnar decoding of ROS 2 CDR messages from a bag's own ``ros2msg`` schema (no ROS imports).

The schema text stored in the bag (root definition, then ``MSG: pkg/Type`` sections) is parsed
and compiled into one Python function per type that turns a serialized message into a flat
tuple, one value per leaf field, with runs of fixed-size fields read by a single
``struct.unpack_from``. A topic's messages then become numpy columns named by dotted paths
(``header.stamp.sec``, ``q_lvlh_to_body.w``); arrays and sequences give 2-D columns (one row
per message), and a field of a sequence of messages gives one 2-D column per leaf
(``tip_deflection_body_m.x``). Encoding: CDR little or big endian (XCDR1, as Fast DDS and
Cyclone DDS write ROS 2 messages), alignment counted from the end of the 4-byte encapsulation
header; a sequence's elements are aligned only when it is not empty (Fast CDR's rule).
"""
from __future__ import annotations

import re
import struct
from dataclasses import dataclass

import numpy as np

_PRIM = {"bool": ("?", 1), "byte": ("B", 1), "char": ("B", 1), "uint8": ("B", 1), "int8": ("b", 1),
         "uint16": ("H", 2), "int16": ("h", 2), "uint32": ("I", 4), "int32": ("i", 4),
         "uint64": ("Q", 8), "int64": ("q", 8), "float32": ("f", 4), "float64": ("d", 8)}
_DTYPE = {"?": np.bool_, "B": np.uint8, "b": np.int8, "H": np.uint16, "h": np.int16, "I": np.uint32,
          "i": np.int32, "Q": np.uint64, "q": np.int64, "f": np.float32, "d": np.float64}
_BUILTIN = {"builtin_interfaces/Time": "int32 sec\nuint32 nanosec\n",
            "builtin_interfaces/Duration": "int32 sec\nuint32 nanosec\n"}
_FIELD = re.compile(r"^([a-zA-Z0-9_/]+(?:<=\d+)?)(\[(<=)?(\d*)\])?\s+([a-zA-Z0-9_]+)\s*(.*)$")
_SECTION = re.compile(r"^={80}\s*$", re.M)


class SchemaError(ValueError):
    """A schema this decoder cannot compile, said in one line."""


@dataclass(frozen=True)
class Field:
    type: str          # primitive name, "string", or a full message type pkg/Type
    name: str
    array: str         # "" scalar, "fixed", "seq"
    length: int        # fixed length, or the bound of a bounded sequence (0: none)


def _norm(type_name: str, package: str) -> str:
    if type_name in _PRIM or type_name in ("string", "wstring"):
        return type_name
    if type_name == "time":
        return "builtin_interfaces/Time"
    if type_name == "duration":
        return "builtin_interfaces/Duration"
    if type_name == "Header":
        return "std_msgs/Header"
    parts = type_name.split("/")
    if len(parts) == 1:
        return f"{package}/{parts[0]}"
    return f"{parts[0]}/{parts[-1]}"


def parse_schema(root_type: str, text: str) -> dict[str, list[Field]]:
    """Every type of a ``ros2msg`` schema text: ``{pkg/Type: [Field, ...]}``."""
    root = _norm(root_type, "")
    sections = _SECTION.split(text)
    defs = {root: sections[0]}
    for sec in sections[1:]:
        lines = sec.strip("\n").split("\n", 1)
        if not lines[0].startswith("MSG: "):
            raise SchemaError(f"schema of {root_type}: a section starts with {lines[0][:40]!r}, not 'MSG: '")
        defs[_norm(lines[0][5:].strip(), "")] = lines[1] if len(lines) > 1 else ""
    for name, body in _BUILTIN.items():
        defs.setdefault(name, body)
    out = {}
    for name, body in defs.items():
        pkg = name.split("/")[0]
        fields = []
        for line in body.splitlines():
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            m = _FIELD.match(line)
            if not m:
                raise SchemaError(f"schema of {root_type}: cannot read the line {line!r} of {name}")
            typ, arr, bounded, n, fname, rest = m.groups()
            if rest.startswith("="):
                continue                                      # a constant
            typ = typ.split("<=")[0]                          # a bounded string reads as a string
            kind = "" if not arr else ("seq" if bounded or not n else "fixed")
            fields.append(Field(_norm(typ, pkg), fname, kind, int(n) if n else 0))
        out[name] = fields
    return out


class _Gen:
    """Emits the source of the decoding functions. The offset is known modulo ``kmod`` (to be
    ``kval``) after fixed-size fields, so that their padding is static and a run of them is
    read by one ``unpack_from``; after a string or a sequence only a dynamic alignment works."""

    def __init__(self, types: dict[str, list[Field]], kmod: int = 8):
        self.types = types
        self.lines: list[str] = []
        self.kmod, self.kval = kmod, 0
        self.run: list[tuple[str, str]] = []      # pending (struct code, value name)
        self.nvar = 0
        self.columns: list[tuple[str, str, str]] = []   # (path, kind, struct code or 'str')
        self.values: list[str] = []

    def var(self) -> str:
        self.nvar += 1
        return f"v{self.nvar}"

    def emit(self, s: str) -> None:
        self.lines.append("    " + s)

    def flush(self) -> None:
        if not self.run:
            return
        fmt = "".join(c for c, _ in self.run)
        names = [v for _, v in self.run if v]
        size = struct.calcsize("=" + fmt)
        if names:
            self.emit(f"{', '.join(names)}{',' if len(names) == 1 else ''} = unpack_from('§{fmt}', b, o)")
        self.emit(f"o += {size}")
        self.run = []

    def advance(self, nbytes: int) -> None:
        self.kval = (self.kval + nbytes) % self.kmod

    def unknown(self) -> None:
        self.kmod, self.kval = 1, 0

    def align(self, a: int) -> None:
        if a == 1:
            return
        if a <= self.kmod:
            pad = (-self.kval) % a
            if pad:
                self.run.append((f"{pad}x", ""))
                self.advance(pad)
        else:
            self.flush()
            self.emit(f"o += (4 - o) & {a - 1}")
            self.kmod, self.kval = a, 0

    def prim(self, code: str, size: int) -> str:
        self.align(size)
        v = self.var()
        self.run.append((code, v))
        self.advance(size)
        return v

    def length(self) -> str:
        """A uint32 length (of a string or a sequence), read now; what follows it has a
        length the generator cannot know."""
        self.align(4)
        n = self.prim("I", 4)
        self.flush()
        self.unknown()
        return n

    def string(self) -> str:
        n = self.length()
        v = self.var()
        self.emit(f"{v} = b[o:o + {n} - 1].decode('utf-8', 'replace'); o += {n}")
        return v

    def count(self, f: Field) -> str:
        return str(f.length) if f.array == "fixed" else self.length()

    def field(self, f: Field, path: str) -> None:
        if f.array == "":
            self.scalar(f.type, path)
            return
        n = self.count(f)
        if f.type in _PRIM:
            code, size = _PRIM[f.type]
            v = self.var()
            if f.array == "fixed":
                self.align(size)
                self.flush()
                self.emit(f"{v} = b[o:o + {f.length * size}]; o += {f.length * size}")
                self.advance(f.length * size)
            else:
                self.flush()
                self.emit(f"if {n}: o += (4 - o) & {size - 1}")
                self.emit(f"{v} = b[o:o + {n} * {size}]; o += {n} * {size}")
                self.unknown()
            self.columns.append((path, "raw", code))
            self.values.append(v)
        elif f.type == "string":
            self.flush()
            v = self.var()
            self.emit(f"{v} = []")
            self.emit(f"for _ in range({n}):")
            self.emit("    o += (4 - o) & 3; (k,) = unpack_from('§I', b, o); o += 4")
            self.emit(f"    {v}.append(b[o:o + k - 1].decode('utf-8', 'replace')); o += k")
            self.unknown()
            self.columns.append((path, "vec", "str"))
            self.values.append(v)
        else:
            self.seq_of_messages(f.type, n, path)

    def scalar(self, typ: str, path: str) -> None:
        if typ in _PRIM:
            code, size = _PRIM[typ]
            self.values.append(self.prim(code, size))
            self.columns.append((path, "scalar", code))
        elif typ == "string":
            self.values.append(self.string())
            self.columns.append((path, "scalar", "str"))
        elif typ == "wstring":
            raise SchemaError(f"field {path}: wstring is not supported")
        else:
            if typ not in self.types:
                raise SchemaError(f"field {path}: type {typ} is not defined in the schema")
            for sub in self.types[typ]:
                self.field(sub, f"{path}.{sub.name}" if path else sub.name)

    def seq_of_messages(self, typ: str, n: str, path: str) -> None:
        """A sequence of messages, decoded inline with dynamic alignment (an element's layout
        does not depend on its index). Flat elements give one 2-D column per leaf; elements
        that hold arrays themselves (``rcl_interfaces/Parameter``) give one column of lists
        of ``{leaf path: value}`` dicts."""
        self.flush()
        sub = _Gen(self.types, kmod=1)
        sub.nvar = self.nvar                   # one numbering: the element's names stay unique
        sub.scalar(typ, "")
        sub.flush()
        self.nvar = sub.nvar
        flat = all(k == "scalar" for _, k, _ in sub.columns)
        lists = [self.var() for _ in sub.values] if flat else [self.var()]
        for lst in lists:
            self.emit(f"{lst} = []")
        self.emit(f"for _ in range({n}):")
        self.lines.extend("    " + ln for ln in sub.lines)
        if flat:
            for lst, val in zip(lists, sub.values):
                self.emit(f"    {lst}.append({val})")
        else:
            items = ", ".join(f"{sp!r}: {val}" for (sp, _, _), val in zip(sub.columns, sub.values))
            self.emit(f"    {lists[0]}.append({{{items}}})")
        self.unknown()
        if flat:
            for (sp, _, code), lst in zip(sub.columns, lists):
                self.columns.append((f"{path}.{sp}" if sp else path, "vec", code))
                self.values.append(lst)
        else:
            self.columns.append((path, "vec", "obj"))
            self.values.append(lists[0])


@dataclass
class Decoder:
    """``decode(buf) -> tuple`` of one message's leaf values, and what each value is."""

    type_name: str
    columns: list          # [(path, 'scalar' | 'vec' | 'raw', struct code | 'str' | 'obj')]
    decode_le: object
    decode_be: object
    source: str

    def decode(self, buf: bytes) -> tuple:
        return (self.decode_be if buf[1] == 0 else self.decode_le)(buf)


def compile_decoder(type_name: str, schema_text: str) -> Decoder:
    """Compile the decoder of ``type_name`` from its ``ros2msg`` schema text."""
    types = parse_schema(type_name, schema_text)
    g = _Gen(types)
    g.scalar(_norm(type_name, ""), "")
    g.flush()
    body = "\n".join(g.lines) or "    pass"
    src = (f"def decode(b, unpack_from=unpack_from):\n    o = 4\n{body}\n"
           f"    return ({', '.join(g.values)}{',' if len(g.values) == 1 else ''})\n")
    fns = {}
    for endian in ("<", ">"):
        ns = {"unpack_from": struct.unpack_from}
        exec(compile(src.replace("§", endian), f"<cdr {type_name}>", "exec"), ns)
        fns[endian] = ns["decode"]
    return Decoder(type_name, g.columns, fns["<"], fns[">"], src)


def columns(decoder: Decoder, payloads: list[bytes]) -> dict[str, np.ndarray]:
    """Decode ``payloads`` into ``{path: array}``: scalars give 1-D arrays, arrays and
    sequences 2-D ones (an object array of 1-D arrays when their lengths differ)."""
    n = len(payloads)
    little = {p[1] == 1 for p in payloads}
    if len(little) > 1:
        raise SchemaError(f"{decoder.type_name}: little- and big-endian messages on one topic")
    endian = "<" if little != {False} else ">"
    f = decoder.decode_le if endian == "<" else decoder.decode_be
    try:
        rows = [f(p) for p in payloads]
    except (struct.error, UnicodeDecodeError, IndexError) as exc:
        raise SchemaError(f"{decoder.type_name}: a message does not match the schema ({exc})") from None
    cols = list(zip(*rows)) if rows else [()] * len(decoder.columns)
    return {path: _array(kind, code, vals, n, endian)
            for (path, kind, code), vals in zip(decoder.columns, cols)}


def _array(kind: str, code: str, vals, n: int, endian: str) -> np.ndarray:
    if code in ("str", "obj"):
        wire = native = np.dtype(object)
    else:
        wire = np.dtype(_DTYPE[code]).newbyteorder(endian)      # as the bytes are
        native = wire.newbyteorder("=")
    if kind == "scalar":
        return np.array(vals, dtype=native)
    if kind == "raw":                               # primitive arrays: the bytes as they are
        lens = {len(v) for v in vals}
        if len(lens) <= 1:
            width = (lens.pop() if lens else 0) // wire.itemsize
            return np.frombuffer(b"".join(vals), dtype=wire).reshape(n, width).astype(native)
        vals = [np.frombuffer(v, dtype=wire).astype(native) for v in vals]
    lens = {len(v) for v in vals}
    if len(lens) <= 1:
        width = lens.pop() if lens else 0
        if native != object and n and width:
            return np.array(vals, dtype=native)
        a = np.empty((n, width), dtype=native)
        for i, v in enumerate(vals):
            a[i, :] = v
        return a
    a = np.empty(n, dtype=object)
    for i, v in enumerate(vals):
        a[i] = np.asarray(v, dtype=native) if native != object else list(v)
    return a
