"""Message definitions and type hashes as rosbag2 stores them (no ROS imports).

``full_definition`` rebuilds the ``ros2msg`` schema text exactly as rosbag2's MCAP storage
plugin does (``MessageDefinitionCache::get_full_text``): the root ``.msg`` text, then for each
dependency, depth first and in sorted order, once each, ``"\\n" + "=" * 80 + "\\nMSG: pkg/Type\\n"``
followed by that type's ``.msg`` text. ``.msg`` files are found under ``share/<pkg>/msg`` of the
prefixes in ``AMENT_PREFIX_PATH``. ``type_hash`` reads the RIHS01 hash that
rosidl_generator_type_description wrote beside the ``.msg`` file.
"""
from __future__ import annotations

import json
import os
import re
from functools import lru_cache
from pathlib import Path

_TYPENAME = re.compile(r"^([a-zA-Z][a-zA-Z0-9_]*)/((?:msg|srv|action)/)?([a-zA-Z][a-zA-Z0-9_]*)$")
_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
               "int32", "uint32", "int64", "uint64", "string"}
DELIMITER = "=" * 80 + "\n"


def _split(type_name: str) -> tuple[str, str, str]:
    m = _TYPENAME.match(type_name)
    if not m:
        raise ValueError(f"type name {type_name!r} is not of the form pkg/msg/Type")
    return m.group(1), (m.group(2) or "msg/").rstrip("/"), m.group(3)


@lru_cache(maxsize=None)
def _share_file(package: str, rel: str) -> Path:
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            f = Path(prefix) / "share" / package / rel
            if f.is_file():
                return f
    raise FileNotFoundError(f"share/{package}/{rel} not found in AMENT_PREFIX_PATH")


def msg_text(type_name: str) -> str:
    pkg, ns, name = _split(type_name)
    return _share_file(pkg, f"{ns}/{name}.msg").read_text()


def dependencies(text: str, package: str) -> list[str]:
    deps = set()
    for m in _FIELD_TYPE.finditer(text):
        t = m.group(1)
        if t in _PRIMITIVES:
            continue
        deps.add(t if "/" in t else f"{package}/{t}")
    return sorted(deps)


def full_definition(type_name: str) -> str:
    """The ros2msg schema text of ``type_name`` with all its dependencies."""
    seen: set[str] = set()

    def rec(name: str, depth: int) -> str:
        if depth <= 0:
            raise RecursionError(f"definition of {type_name} nests too deeply")
        text = msg_text(name)
        out = text
        for dep in dependencies(text, _split(name)[0]):
            if dep not in seen:
                seen.add(dep)
                out += "\n" + DELIMITER + "MSG: " + dep + "\n" + rec(dep, depth - 1)
        return out

    return rec(type_name, 50)


def type_hash(type_name: str) -> str:
    """RIHS01 type-description hash of ``type_name`` ('' if the package ships none)."""
    try:
        pkg, ns, name = _split(type_name)
        data = json.loads(_share_file(pkg, f"{ns}/{name}.json").read_text())
    except (FileNotFoundError, ValueError):
        return ""
    full = f"{pkg}/{ns}/{name}"
    for entry in data.get("type_hashes", []):
        if entry.get("type_name") == full:
            return entry["hash_string"]
    return ""


def schema_for(type_name: str) -> tuple[str, str]:
    """``(encoding, text)`` of the schema rosbag2 Jazzy stores for ``type_name``: the
    ``ros2msg`` text when the ``.msg`` files are found; else the type's ``.idl`` as ``ros2idl``
    (its root definition behind the ``IDL:`` delimiter; included IDL files are not followed
    here); else an empty definition with an empty encoding, which rosbag2 writes
    (``MessageDefinition::empty_message_definition_for``) and goes on recording."""
    try:
        return "ros2msg", full_definition(type_name)
    except (FileNotFoundError, ValueError, RecursionError):
        pass
    try:
        pkg, ns, name = _split(type_name)
        idl = _share_file(pkg, f"{ns}/{name}.idl").read_text()
        return "ros2idl", DELIMITER + f"IDL: {pkg}/{ns}/{name}\n" + idl
    except (FileNotFoundError, ValueError):
        return "", ""
