"""YAML in and out, with libyaml's C parser and emitter where the PyYAML wheel has them (some
ten times faster than the pure-Python ones: a bag's metadata is read and written at every
run's end), and numbers read as people write them (``1e9`` is a float; YAML 1.1 alone makes
it a string). No numpy, no ROS: the bag writer and the CLI's start use it."""
from __future__ import annotations

import re

import yaml


class Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """PyYAML's safe loader (libyaml's parser where the wheel has it), reading numbers as
    people write them and as the ROS parameter parser reads them: ``1e9`` and ``1.5e-3`` are
    floats."""


Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."))

#: the safe emitter (libyaml's where available: the same text as PyYAML's own, checked in a test)
Dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


def load(text: str):
    """``yaml.safe_load`` with :class:`Loader`."""
    return yaml.load(text, Loader=Loader)


def dump(data, **kw) -> str:
    """``yaml.safe_dump`` with :data:`Dumper` (same keywords: ``sort_keys``, ...)."""
    return yaml.dump(data, Dumper=Dumper, **kw)
