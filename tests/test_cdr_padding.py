"""CDR padding zeroed: the same message gives the same bytes whatever its padding held, its
fields untouched (it decodes to the same values), and only alignment gaps are touched."""
import pytest

pytest.importorskip("rclpy")


def _messages():
    from geometry_msgs.msg import Point, TransformStamped
    from tf2_msgs.msg import TFMessage
    from visualization_msgs.msg import Marker, MarkerArray
    t = TFMessage(transforms=[TransformStamped(), TransformStamped()])
    t.transforms[0].header.frame_id, t.transforms[0].child_frame_id = "mci", "lvlh"
    t.transforms[1].header.frame_id, t.transforms[1].child_frame_id = "lvlh", "body1"    # odd lengths: padding
    t.transforms[1].transform.rotation.w = 0.5
    m = MarkerArray(markers=[Marker(ns="booms", type=Marker.LINE_STRIP, points=[Point(x=1.0), Point(y=-2.0)]),
                             Marker(ns="b", text="t = 1.0 s", type=Marker.TEXT_VIEW_FACING), Marker()])
    return [("tf2_msgs/msg/TFMessage", t), ("visualization_msgs/msg/MarkerArray", m)]


@pytest.mark.parametrize("case", range(2))
def test_zeroed_padding_makes_the_bytes_of_a_message_unique(case):
    from rclpy.serialization import deserialize_message, serialize_message
    from marsis_sim.bag.cdr_padding import PaddingZeroer, padding_mask
    name, msg = _messages()[case]
    z = PaddingZeroer(name)
    raw = serialize_message(msg)
    mask = padding_mask(raw, z.root, z.types)
    gaps = [i for i, m in enumerate(mask) if not m]
    assert gaps, "the message has alignment padding"
    dirty = bytearray(raw)
    for i in gaps:                               # what an uninitialised buffer may hold there
        dirty[i] = 0xA5
    assert deserialize_message(bytes(dirty), type(msg)) == msg          # padding carries nothing
    clean = z(raw)
    assert z(bytes(dirty)) == clean                                      # the same bytes either way
    assert all(clean[i] == 0 for i in gaps)
    assert all(clean[i] == raw[i] for i, m in enumerate(mask) if m)      # every field's byte kept
    assert deserialize_message(clean, type(msg)) == msg
    assert len(gaps) < 0.3 * len(raw)                                     # padding, not the payload
