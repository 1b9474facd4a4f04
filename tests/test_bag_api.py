"""The bag API (issue #8): the CDR decoder against an independent encoder (mcap_ros2's), the
tolerant scanner against mcap's own reader, and files cut at random offsets."""
from __future__ import annotations

import struct

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer
from mcap_ros2._dynamic import serialize_dynamic

from marsis_sim.bag.cdr import columns, compile_decoder
from marsis_sim.bag.dataset import open_bag
from marsis_sim.bag.mcap_scan import scan

EVERYTHING = """\
bool flag
byte b
char c
int8 i8
uint8 u8
int16 i16
uint16 u16
int32 i32
uint32 u32
int64 i64
uint64 u64
float32 f32
float64 f64
uint8 CONSTANT=7  # a constant, not a field
string name
float64 after_string
int16[3] fixed_small
float64[2] fixed
string[2] fixed_names
uint8[] bytes
float64[] doubles
int32[<=4] bounded
string<=8 short_name
string[] names
geometry_msgs/Point[] points
bool last
================================================================================
MSG: geometry_msgs/Point
float64 x 0.0
float64 y
float64 z
"""


def random_everything(rng: np.random.Generator) -> dict:
    def word():
        return "".join(rng.choice(list("abcdefgh"), size=int(rng.integers(0, 9))))
    n = int(rng.integers(0, 4))
    return {"flag": bool(rng.integers(2)), "b": int(rng.integers(256)), "c": int(rng.integers(128)),
            "i8": int(rng.integers(-128, 128)), "u8": int(rng.integers(256)),
            "i16": int(rng.integers(-2**15, 2**15)), "u16": int(rng.integers(2**16)),
            "i32": int(rng.integers(-2**31, 2**31)), "u32": int(rng.integers(2**32)),
            "i64": int(rng.integers(-2**62, 2**62)), "u64": int(rng.integers(2**63)),
            "f32": float(np.float32(rng.normal())), "f64": float(rng.normal()), "name": word(),
            "after_string": float(rng.normal()), "fixed_small": [int(v) for v in rng.integers(-9, 9, 3)],
            "fixed": rng.normal(size=2).tolist(), "fixed_names": [word(), word()],
            "bytes": bytes(rng.integers(0, 256, int(rng.integers(0, 5))).astype(np.uint8)),
            "doubles": rng.normal(size=int(rng.integers(0, 3))).tolist(),
            "bounded": [int(v) for v in rng.integers(-5, 5, int(rng.integers(0, 5)))],
            "short_name": word(), "names": [word() for _ in range(int(rng.integers(0, 3)))],
            "points": [{"x": float(rng.normal()), "y": float(rng.normal()), "z": float(rng.normal())}
                       for _ in range(n)], "last": bool(rng.integers(2))}


def test_decoder_reads_what_an_independent_encoder_wrote():
    """300 random messages of a type with every primitive, fixed arrays, bounded and unbounded
    sequences (empty ones too), strings of every length (alignment after each), a constant,
    a default value and a sequence of messages, encoded by mcap_ros2: every field back."""
    rng = np.random.default_rng(8)
    enc = serialize_dynamic("test_msgs/msg/Everything", EVERYTHING)["test_msgs/msg/Everything"]
    msgs = [random_everything(rng) for _ in range(300)]
    payloads = [enc(m) for m in msgs]
    dec = compile_decoder("test_msgs/msg/Everything", EVERYTHING)
    for m, p in zip(msgs, payloads):
        row = dict(zip([c[0] for c in dec.columns], dec.decode(p)))
        for k in ("flag", "b", "c", "i8", "u8", "i16", "u16", "i32", "u32", "i64", "u64", "f32", "f64",
                  "name", "after_string", "short_name", "last"):
            assert row[k] == m[k], k
        assert list(np.frombuffer(row["fixed"], "<f8")) == m["fixed"]
        assert list(np.frombuffer(row["fixed_small"], "<i2")) == m["fixed_small"]
        assert bytes(row["bytes"]) == m["bytes"]
        assert list(np.frombuffer(row["doubles"], "<f8")) == m["doubles"]
        assert list(np.frombuffer(row["bounded"], "<i4")) == m["bounded"]
        assert row["fixed_names"] == m["fixed_names"] and row["names"] == m["names"]
        assert row["points.x"] == [q["x"] for q in m["points"]]
        assert row["points.z"] == [q["z"] for q in m["points"]]
    cols = columns(dec, payloads)
    assert cols["i64"].dtype == np.int64 and cols["i64"].tolist() == [m["i64"] for m in msgs]
    assert cols["fixed"].shape == (300, 2) and cols["fixed"][17].tolist() == msgs[17]["fixed"]
    assert cols["doubles"].dtype == object                       # lengths differ: one array per row
    assert cols["doubles"][5].tolist() == msgs[5]["doubles"]
    assert "CONSTANT" not in cols


def test_decoder_reads_big_endian_cdr():
    text = "uint16 a\nfloat64 b\nstring c\nfloat32[] d\n"
    body = struct.pack(">H6xd", 513, -2.5) + struct.pack(">I", 4) + b"abc\0" + struct.pack(">I", 2) + \
        struct.pack(">ff", 1.5, -3.0)
    p = b"\x00\x00\x00\x00" + body                                       # CDR_BE
    c = columns(compile_decoder("t/msg/B", text), [p, p])
    assert c["a"].tolist() == [513, 513] and c["b"].tolist() == [-2.5, -2.5] and c["c"].tolist() == ["abc"] * 2
    assert c["d"].tolist() == [[1.5, -3.0]] * 2


def test_marsis_messages_decode_as_mcap_ros2_decodes_them():
    """Every project message type, random values, both decoders on the same bytes."""
    from marsis_sim.bag.msgdefs import full_definition
    rng = np.random.default_rng(3)
    for name in ("AttitudeState", "WheelState", "BoomState", "OrbitState", "AdcsStatus",
                 "DisturbanceTorque", "WheelTorqueCommand", "RecorderStatus", "StateSample"):
        typ = f"marsis_msgs/msg/{name}"
        text = full_definition(typ)
        enc = serialize_dynamic(typ, text)[typ]
        dec = compile_decoder(typ, text)
        msgs = []
        for _ in range(20):
            m = _random_from_columns(dec.columns, rng)
            msgs.append(m)
        payloads = [enc(_nest(m, dec.columns)) for m in msgs]
        cols = columns(dec, payloads)
        for i, m in enumerate(msgs):
            for path, v in m.items():
                got = cols[path][i]
                got = got.tolist() if isinstance(got, np.ndarray) else got
                assert got == v, (typ, path)


def _random_from_columns(cols, rng) -> dict:
    """Random values for each leaf, with sequence lengths shared by the leaves of one sequence."""
    out, lens = {}, {}
    for path, kind, code in cols:
        root = path.rsplit(".", 1)[0] if kind == "vec" and "." in path else path
        n = lens.setdefault(root, int(rng.integers(0, 4))) if kind in ("vec", "raw") else None

        def one():
            if code == "str":
                return "".join(rng.choice(list("xyz_"), size=int(rng.integers(0, 6))))
            if code == "d":
                return float(rng.normal())
            if code == "?":
                return bool(rng.integers(2))
            return int(rng.integers(0, 200))
        if path.startswith("header.stamp"):
            out[path] = int(rng.integers(0, 2**31 - 1))
        else:
            out[path] = [one() for _ in range(n)] if n is not None else one()
    return out


def _nest(flat: dict, cols) -> dict:
    """``{'a.b': v}`` -> ``{'a': {'b': v}}``; the leaves of a sequence of messages (the decoder's
    'vec' columns with a dotted path) become one list of dicts."""
    out: dict = {}
    seqs: dict = {}
    for path, kind, _code in cols:
        v = flat[path]
        if kind == "vec" and "." in path:
            root, leaf = path.rsplit(".", 1)
            seqs.setdefault(root, {})[leaf] = v
            continue
        d = out
        parts = path.split(".")
        for p in parts[:-1]:
            d = d.setdefault(p, {})
        d[parts[-1]] = v
    for name, leaves in seqs.items():
        n = len(next(iter(leaves.values())))
        out[name] = [{k: leaves[k][i] for k in leaves} for i in range(n)]
    return out


def write_mcap(path, n=400, compression=CompressionType.ZSTD, chunk_size=2048):
    """An MCAP file of ``n`` std_msgs/String messages on two topics, small chunks."""
    text = "string data\n"
    enc = serialize_dynamic("std_msgs/msg/String", text)["std_msgs/msg/String"]
    with open(path, "wb") as f:
        w = Writer(f, chunk_size=chunk_size, compression=compression)
        w.start(profile="ros2", library="test")
        sid = w.register_schema("std_msgs/msg/String", "ros2msg", text.encode())
        ch = [w.register_channel(t, "cdr", sid, {"offered_qos_profiles": ""}) for t in ("/a", "/b")]
        for k in range(n):
            w.add_message(ch[k % 2], log_time=k * 1000, publish_time=k * 1000 + 7, sequence=k,
                          data=enc({"data": f"message {k:05d} " + "x" * (k % 37)}))
        w.finish()
    return path


def reference_messages(path):
    with open(path, "rb") as f:
        return [(c.topic, m.log_time, m.publish_time, m.sequence, m.data)
                for _s, c, m in make_reader(f).iter_messages(log_time_order=False)]


def scanned(buf):
    s = scan(buf)
    idx = {cid: 0 for cid in s.data}
    out = []
    for cid in s.order:
        i = idx[cid]
        idx[cid] += 1
        out.append((s.channels[cid].topic, s.log_time[cid][i], s.publish_time[cid][i], s.sequence[cid][i],
                    s.data[cid][i]))
    return s, out


@pytest.mark.parametrize("compression", [CompressionType.ZSTD, CompressionType.LZ4, CompressionType.NONE])
def test_scanner_reads_what_mcaps_reader_reads(tmp_path, compression):
    f = write_mcap(tmp_path / "a.mcap", compression=compression)
    s, got = scanned(f.read_bytes())
    assert s.closed and s.damage == "" and s.profile == "ros2"
    assert got == reference_messages(f)


def test_a_file_cut_anywhere_keeps_every_complete_message(tmp_path):
    """Uncompressed chunks: every message whose bytes lie wholly before the cut comes back, in
    order and intact, and one line says what is lost; 80 random cuts."""
    f = write_mcap(tmp_path / "a.mcap", compression=CompressionType.NONE)
    buf = f.read_bytes()
    ref = reference_messages(f)
    ends = [buf.index(m[4]) + len(m[4]) for m in ref]                       # payloads are unique
    rng = np.random.default_rng(1)
    for cut in sorted(rng.integers(8, len(buf), 80)):
        s, got = scanned(buf[:cut])
        complete = sum(e <= cut for e in ends)
        assert got == ref[:complete], cut
        assert s.damage and "\n" not in s.damage and not s.closed


def test_a_compressed_file_cut_anywhere_keeps_a_prefix_and_every_closed_chunk(tmp_path):
    """zstd chunks: what comes back is an intact prefix that holds at least every message of
    the chunks wholly before the cut; the opened bag says what was lost in one line."""
    f = write_mcap(tmp_path / "a.mcap")
    buf = f.read_bytes()
    ref = reference_messages(f)
    with open(f, "rb") as fh:
        chunks = [(ci.chunk_start_offset + ci.chunk_length, ci.message_end_time)
                  for ci in make_reader(fh).get_summary().chunk_indexes]
    rng = np.random.default_rng(2)
    for cut in sorted(rng.integers(8, len(buf), 60)):
        s, got = scanned(buf[:cut])
        whole = [t for end, t in chunks if end <= cut]
        at_least = sum(1 for m in ref if whole and m[1] <= max(whole))
        assert got == ref[:len(got)] and len(got) >= at_least, cut
        cut_file = tmp_path / f"cut{cut}.mcap"
        cut_file.write_bytes(buf[:cut])
        if got:
            bag = open_bag(cut_file)
            assert bag.message_count == len(got) and bag.damage and "\n" not in bag.damage


def test_open_bag_gives_columns_with_time_and_step(tmp_path):
    from marsis_sim.bag.writer import BagWriter
    from marsis_sim.bag.msgdefs import full_definition
    typ = "marsis_msgs/msg/WheelTorqueCommand"
    enc = serialize_dynamic(typ, full_definition(typ))[typ]
    w = BagWriter(tmp_path / "b")
    w.add_topic("/marsis/wheel_cmd", typ, [])
    for k in range(50):
        t = 5_000_000_000 + k * 100_000_000
        w.write("/marsis/wheel_cmd", enc({"header": {"stamp": {"sec": t // 10**9, "nanosec": t % 10**9},
                                                     "frame_id": ""}, "step": k,
                                          "motor_torque_nm": [0.1 * k, -0.2, 0.0]}), t)
    w.close()
    for path in (tmp_path / "b", tmp_path / "b" / "b_0.mcap"):
        cmd = open_bag(path)["/marsis/wheel_cmd"]
        assert cmd.step.tolist() == list(range(50))
        np.testing.assert_allclose(cmd.t, np.arange(50) * 0.1, atol=1e-12)
        assert cmd["motor_torque_nm"].shape == (50, 3) and cmd["motor_torque_nm"][7, 0] == pytest.approx(0.7)


def test_the_start_of_a_sim_time_bag_is_its_first_clock_tick_when_the_recorder_lagged():
    """A sim-time recorder logs what comes before its clock is set at time 0; a recorder that
    lagged (a loaded machine) set its clock only 1.03 s of simulation in, and every stamp was
    then 1.03 s before the bag's start. The first recorded /clock tick is the start then."""
    from marsis_sim.bag.dataset import _start_ns
    e = 1_119_225_600_000_000_000                       # 2005-06-20, the mission epoch
    lagged = [[0, 0, e + 1_030_000_000], [0, e + 1_040_000_000]]
    assert _start_ns(lagged, e) == e
    assert _start_ns(lagged, None) == e + 1_030_000_000     # no clock recorded: the first time set
    assert _start_ns(lagged, e + 2_000_000_000) == e + 1_030_000_000   # a clock after that: not it
    assert _start_ns([[e + 5, e + 6], [e + 7]], e) == e + 5     # no unset times: the earliest log time
    assert _start_ns([[0, 3], [5]], 1) == 0                     # wall-time-less test bags: as before


def test_metadata_yaml_by_libyaml_is_the_text_of_pyyamls_own_emitter(tmp_path):
    """The bag's metadata.yaml and each channel's offered QoS are written with libyaml's
    emitter (ten times faster): the same text as PyYAML's pure-Python one, and read back to
    the same values; a number people write as 1e9 stays a number."""
    import yaml
    from marsis_sim import yamlio
    from marsis_sim.bag.writer import BagWriter, qos_dict
    assert yamlio.Dumper is yaml.CSafeDumper and issubclass(yamlio.Loader, yaml.CSafeLoader)
    w = BagWriter(tmp_path / "b", run={"name": "x", "planned_duration_s": 1e9})
    q = [qos_dict("keep_last", 10, "reliable", "volatile", "automatic", None, 5_000_000_000, None)]
    w.add_topic("/marsis/attitude", "marsis_msgs/msg/AttitudeState", q)
    w.add_topic("/clock", "rosgraph_msgs/msg/Clock", [])
    w.write("/clock", b"\x00\x01\x00\x00" + bytes(8), 1_119_225_600_000_000_000)
    w.close()
    text = (tmp_path / "b" / "metadata.yaml").read_text()
    meta = yaml.safe_load(text)
    assert text == yaml.safe_dump(meta, sort_keys=False)                    # PyYAML's own emitter
    assert yamlio.load(text) == meta
    topics = {t["topic_metadata"]["name"]: t for t in meta["rosbag2_bagfile_information"]["topics_with_message_count"]}
    assert topics["/marsis/attitude"]["topic_metadata"]["offered_qos_profiles"] == q
    assert topics["/marsis/attitude"]["topic_metadata"]["offered_qos_profiles"][0]["lifespan"] == {"sec": 5, "nsec": 0}
    assert topics["/clock"]["topic_metadata"]["offered_qos_profiles"] == [] and topics["/clock"]["message_count"] == 1
    assert yamlio.load("a: 1e9\nb: 2.5E-3\n") == {"a": 1e9, "b": 2.5e-3}
