"""``marsis export BAG --csv DIR``: one CSV file per topic, flattened field names.

Columns: ``log_time_ns``, ``t_s`` (header stamp, else log time, seconds since the bag's
start), then every leaf field by its dotted path; an array field of fixed width ``n`` becomes
``name[0]`` .. ``name[n-1]``, and fields of a sequence of messages ``name.x[0]`` ... A topic
whose arrays change length from message to message writes them as ``;``-separated text. The
file is named after the topic (``/marsis/attitude`` -> ``marsis_attitude.csv``).
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from .dataset import Bag


def _flat(name: str, a: np.ndarray) -> list[tuple[str, list]]:
    if a.ndim == 1 and a.dtype != object:
        return [(name, a.tolist())]
    if a.ndim == 2:
        return [(f"{name}[{i}]", a[:, i].tolist()) for i in range(a.shape[1])]
    return [(name, [";".join(map(str, v)) if isinstance(v, (list, np.ndarray)) else v for v in a])]


def export_csv(bag: Bag, out_dir: str | Path, topics=None) -> list[Path]:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name in sorted(topics or bag.topics):
        td = bag[name]
        cols = [("log_time_ns", td.log_time_ns.tolist()), ("t_s", td.t.tolist())]
        for path, a in td.fields.items():
            cols.extend(_flat(path, a))
        f = out / (name.strip("/").replace("/", "_") + ".csv")
        with open(f, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow([c for c, _ in cols])
            w.writerows(zip(*(v for _, v in cols)))
        written.append(f)
    return written
