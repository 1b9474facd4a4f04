"""Every bag reader takes a bag directory or a bare .mcap and fails with one line (issue #7,
point 4); an unclosed bag is recovered by the next command and flagged as incomplete."""
import struct
from pathlib import Path

import pytest

from conftest import marsis_cli


def marsis(*args):
    return marsis_cli(*args)


def string_cdr(text: str) -> bytes:
    b = text.encode() + b"\0"
    return b"\x00\x01\x00\x00" + struct.pack("<I", len(b)) + b


def chatter_bag(d: Path, close=True) -> Path:
    from marsis_sim.bag.writer import BagWriter
    w = BagWriter(d)
    w.add_topic("/chatter", "std_msgs/msg/String", [])
    for k in range(10):
        w.write("/chatter", string_cdr(f"hello {k}"), k * 1_000_000)
    if close:
        w.close()
    return d


@pytest.mark.parametrize("target, message", [
    ("missing", "no such bag (give a bag directory or a .mcap file)"),
    ("text", "not a bag (give a bag directory or a .mcap file)"),
    ("chatter", "no /marsis/attitude messages to summarise (topics: /chatter)"),
    ("chatter_mcap", "no /marsis/attitude messages to summarise (topics: /chatter)"),
])
def test_summary_fails_with_one_line(tmp_path, target, message):
    paths = {"missing": tmp_path / "nope", "text": tmp_path / "notes.txt",
             "chatter": tmp_path / "chatter", "chatter_mcap": tmp_path / "chatter" / "chatter_0.mcap"}
    (tmp_path / "notes.txt").write_text("hi")
    chatter_bag(tmp_path / "chatter")
    r = marsis("summary", str(paths[target]))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("marsis: error: ") and message in lines[0], r.stderr
    assert r.stdout == ""
    r = marsis("--debug", "summary", str(paths[target]))
    assert "Traceback" in r.stderr                                    # --debug shows it


def test_reader_takes_a_directory_a_bare_mcap_and_a_directory_without_metadata(tmp_path):
    from marsis_sim.bag.reader import decoded
    d = chatter_bag(tmp_path / "chatter")
    a = decoded(d)["/chatter"]
    b = decoded(d / "chatter_0.mcap")["/chatter"]
    (d / "metadata.yaml").unlink()
    c = decoded(d)["/chatter"]
    assert [m.data for m in a] == [m.data for m in b] == [m.data for m in c] == [f"hello {k}" for k in range(10)]


def test_types_without_a_msg_file_fall_back_as_rosbag2_does(tmp_path):
    """rosbag2 Jazzy stores the ``.idl`` (``ros2idl``) when a type has no ``.msg``, and an empty
    definition with an empty encoding when it has neither (a service event type, an unknown
    package), and goes on recording; the recorder used to raise FileNotFoundError."""
    from mcap.reader import make_reader
    from marsis_sim.bag.msgdefs import schema_for
    from marsis_sim.bag.writer import BagWriter
    enc, text = schema_for("std_srvs/srv/Empty")
    assert enc == "ros2idl" and text.startswith("=" * 80 + "\nIDL: std_srvs/srv/Empty\n") and "module std_srvs" in text
    assert schema_for("std_srvs/srv/Empty_Event") == ("", "")
    assert schema_for("no_such_pkg/msg/Thing") == ("", "")
    assert schema_for("std_msgs/msg/String")[0] == "ros2msg"
    w = BagWriter(tmp_path / "b")
    for topic, typ in (("/svc", "std_srvs/srv/Empty_Event"), ("/odd", "no_such_pkg/action/Thing_Feedback"),
                       ("/chatter", "std_msgs/msg/String")):
        w.add_topic(topic, typ, [])
        w.write(topic, string_cdr("x"), 5)
    w.close()
    with open(tmp_path / "b" / "b_0.mcap", "rb") as f:
        summary = make_reader(f).get_summary()
    schemas = {s.name: s for s in summary.schemas.values()}
    assert schemas["std_srvs/srv/Empty_Event"].encoding == "" and schemas["std_srvs/srv/Empty_Event"].data == b""
    assert schemas["std_msgs/msg/String"].encoding == "ros2msg"
    assert sum(summary.statistics.channel_message_counts.values()) == 3


@pytest.mark.parametrize("cmd", [["info"], ["analyze"], ["export", "--csv", "OUT"], ["plot", "--out", "OUT"],
                                 ["play"], ["summary"]])
@pytest.mark.parametrize("target, message", [
    ("missing", "no such bag"), ("text", "not a bag"), ("garbage", "not an MCAP file"),
])
def test_every_bag_command_fails_with_one_line(tmp_path, cmd, target, message):
    """Issue #8: a missing, a non-bag and an unreadable bag: exit 2 and one line, never a traceback."""
    (tmp_path / "notes.txt").write_text("hi")
    (tmp_path / "junk.mcap").write_bytes(b"this is not mcap at all")
    bag = {"missing": tmp_path / "nope", "text": tmp_path / "notes.txt", "garbage": tmp_path / "junk.mcap"}[target]
    args = [cmd[0], str(bag)] + [str(tmp_path / "out") if a == "OUT" else a for a in cmd[1:]]
    r = marsis(*args)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and message in lines[0], r.stderr


def test_analyze_needs_the_run_topics_and_export_writes_flat_columns(tmp_path):
    import csv
    d = chatter_bag(tmp_path / "chatter")
    r = marsis("analyze", str(d))
    assert r.returncode == 2 and "no /marsis/attitude messages to analyse (topics: /chatter)" in r.stderr
    r = marsis("export", str(d), "--csv", str(tmp_path / "csv"))
    assert r.returncode == 0, r.stderr
    rows = list(csv.reader(open(tmp_path / "csv" / "chatter.csv")))
    assert rows[0] == ["log_time_ns", "t_s", "data"] and rows[3] == ["2000000", "0.002", "hello 2"]
    r = marsis("info", str(d))
    assert r.returncode == 0 and "Topic: /chatter | Type: std_msgs/msg/String | Count: 10 | Serialization Format: cdr" \
        in r.stdout and "Messages:          10" in r.stdout


def test_the_mcap_holds_the_rosbag2_metadata_record_at_open_and_at_close(tmp_path):
    """rosbag2's MCAP plugin writes a Metadata record named 'rosbag2' (ROS_DISTRO and the
    serialized bag metadata) after opening and again before closing; readers take the last,
    so that a bare .mcap is self-contained."""
    import yaml
    from mcap.reader import make_reader
    d = chatter_bag(tmp_path / "chatter")
    with open(d / "chatter_0.mcap", "rb") as f:
        recs = [m for m in make_reader(f).iter_metadata() if m.name == "rosbag2"]
    assert len(recs) == 2 and all(r.metadata["ROS_DISTRO"] == "jazzy" for r in recs)
    first = yaml.safe_load(recs[0].metadata["serialized_metadata"])["rosbag2_bagfile_information"]
    last = yaml.safe_load(recs[-1].metadata["serialized_metadata"])["rosbag2_bagfile_information"]
    assert first["message_count"] == 0 and last["message_count"] == 10
    on_disk = yaml.safe_load((d / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert last == on_disk
    from marsis_sim.bag.dataset import open_bag
    assert "serialized_metadata" in open_bag(d / "chatter_0.mcap").metadata_records["rosbag2"]


def test_offered_qos_durations_are_written_as_offered():
    from marsis_sim.bag.writer import INFINITE, qos_dict
    q = qos_dict("unknown", 0, "reliable", "transient_local", "automatic", 9223372036854775807,
                 10_000_000_000, 2_500_000_000)
    assert q["deadline"] == INFINITE and q["lifespan"] == {"sec": 10, "nsec": 0}
    assert q["liveliness_lease_duration"] == {"sec": 2, "nsec": 500_000_000}


def wheel_cmd_bag(d: Path, scale: float) -> Path:
    from mcap_ros2._dynamic import serialize_dynamic
    from marsis_sim.bag.msgdefs import full_definition
    from marsis_sim.bag.writer import BagWriter
    typ = "marsis_msgs/msg/WheelTorqueCommand"
    enc = serialize_dynamic(typ, full_definition(typ))[typ]
    w = BagWriter(d)
    w.add_topic("/marsis/wheel_cmd", typ, [])
    for k in range(30):
        t = k * 100_000_000
        w.write("/marsis/wheel_cmd", enc({"header": {"stamp": {"sec": t // 10**9, "nanosec": t % 10**9}, "frame_id": ""},
                                          "step": k, "motor_torque_nm": [scale * k, 0.0, -scale]}), t)
    w.close()
    return d


def test_plot_overlays_bags_and_plots_any_field(tmp_path):
    a, b = wheel_cmd_bag(tmp_path / "a", 0.01), wheel_cmd_bag(tmp_path / "b", 0.02)
    r = marsis("plot", str(a), str(b), "--out", str(tmp_path / "fig"), "--field", "/marsis/wheel_cmd.motor_torque_nm")
    assert r.returncode == 0, r.stderr
    f = tmp_path / "fig" / "field_marsis_wheel_cmd_motor_torque_nm.png"
    assert f.stat().st_size > 10_000 and "wrote 1 figures" in r.stdout        # no attitude: no standard figure
    r = marsis("plot", str(a), "--out", str(tmp_path / "fig"), "--field", "/marsis/nothing.x")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "no recorded topic is a prefix" in r.stderr
    r = marsis("plot", str(a), "--out", str(tmp_path / "fig"), "--field", "/marsis/wheel_cmd.nope")
    assert r.returncode == 2 and "has no field 'nope'" in r.stderr and r.stderr.count("\n") == 1
