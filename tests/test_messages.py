"""Every custom message type crosses Fast DDS between two nodes with its fields intact."""

from __future__ import annotations

import math

import pytest

pytestmark = pytest.mark.ros

MESSAGE_TYPES = (
    "SuspensionDeflection",
    "TrackPosition",
    "GroundTruth",
    "CreepForceEstimate",
    "AdhesionState",
    "AdhesionEvent",
    "WheelContact",
    "StreamStatus",
)


def _message_class(name: str):
    import rail_adhesion_msgs.msg as msgs

    return getattr(msgs, name)


def _fill(msg, seed: float):
    """Give every field a distinct value derived from its position, recursing into nested types."""
    import builtin_interfaces.msg

    for index, (field, ftype) in enumerate(msg.get_fields_and_field_types().items()):
        value_seed = seed + index + 1
        current = getattr(msg, field)
        if ftype.startswith(("double[", "float[")):
            size = len(current)
            setattr(msg, field, [value_seed + 0.25 * k for k in range(size)])
        elif ftype in ("double", "float"):
            setattr(msg, field, value_seed + 0.5)
        elif ftype.startswith(("uint", "int")):
            setattr(msg, field, int(value_seed) % 200)
        elif ftype == "boolean":
            setattr(msg, field, index % 2 == 0)
        elif ftype == "sequence<string>":
            setattr(msg, field, [f"{field}-a", f"{field}-b"])
        elif ftype.startswith("sequence<uint"):
            setattr(msg, field, [int(value_seed), int(value_seed) + 7])
        elif ftype == "string":
            setattr(msg, field, f"field-{field}")
        elif ftype == "std_msgs/Header":
            current.frame_id = "track"
            current.stamp = builtin_interfaces.msg.Time(sec=int(value_seed), nanosec=123)
        else:
            _fill(current, value_seed * 10)
    return msg


def _assert_equal(sent, received, path: str = ""):
    for field, ftype in sent.get_fields_and_field_types().items():
        a, b = getattr(sent, field), getattr(received, field)
        where = f"{path}{field}"
        if ftype.startswith(("double[", "float[")):
            assert list(b) == pytest.approx(list(a)), where
        elif ftype in ("double", "float"):
            assert math.isclose(a, b, rel_tol=1e-6), where
        elif ftype.startswith("sequence<"):
            assert list(b) == list(a), where
        elif "/" in ftype:
            if ftype == "std_msgs/Header":
                assert (a.stamp.sec, a.stamp.nanosec, a.frame_id) == (
                    b.stamp.sec,
                    b.stamp.nanosec,
                    b.frame_id,
                ), where
            else:
                _assert_equal(a, b, where + ".")
        else:
            assert a == b, where


@pytest.mark.parametrize("type_name", MESSAGE_TYPES)
def test_message_crosses_dds(ros_graph, type_name):
    cls = _message_class(type_name)
    talker = ros_graph.node(f"talker_{type_name.lower()}")
    listener = ros_graph.node(f"listener_{type_name.lower()}")
    received = []
    publisher = talker.create_publisher(cls, f"/test/{type_name.lower()}", 10)
    listener.create_subscription(cls, f"/test/{type_name.lower()}", received.append, 10)
    assert ros_graph.wait_for_subscribers(publisher), "subscription never matched"

    sent = _fill(cls(), seed=3.0)
    publisher.publish(sent)
    assert ros_graph.spin_until(lambda: len(received) >= 1), "message never arrived"
    _assert_equal(sent, received[0])


def test_condition_constants_agree_across_messages():
    expected = {"DRY": 0, "WET": 1, "LOW": 2, "VERY_LOW": 3, "UNKNOWN": 255}
    for name in ("GroundTruth", "AdhesionState", "AdhesionEvent"):
        cls = _message_class(name)
        assert {k: getattr(cls, k) for k in expected} == expected, name


def test_event_status_constants():
    cls = _message_class("AdhesionEvent")
    assert (cls.OPEN, cls.UPDATE, cls.CLOSED) == (0, 1, 2)


def test_nonfinite_fields_finds_scalars_and_arrays_except_documented_nan():
    from rail_adhesion_msgs.msg import AdhesionState, CreepForceEstimate

    from rail_adhesion.ros.nonfinite import nonfinite_fields

    m = CreepForceEstimate()
    assert nonfinite_fields(m) == []
    m.nis = float("nan")
    m.state[3] = float("inf")
    m.response_nis[0] = float("nan")  # documented: the bank gave no value
    assert nonfinite_fields(m) == ["nis", "state"]
    s = AdhesionState()
    s.slope_ratio_lateral = float("nan")  # documented: not fitted
    s.probabilities[2] = float("nan")
    assert nonfinite_fields(s) == ["probabilities"]
    assert nonfinite_fields(s, allowed=frozenset()) == ["slope_ratio_lateral", "probabilities"]


def test_nonfinite_screen_names_the_bad_fields_of_flat_numbers():
    from rail_adhesion.ros.nonfinite import NonfiniteScreen

    nan, inf = float("nan"), float("inf")
    names = ("chainage_m", "state", "nis_dof", "response_nis", "healthy")
    screen = NonfiniteScreen(names, (1, 2, 1, 1, 1))
    assert screen.size == 6
    assert screen([1.0, 1.0, 2.0, 3, nan, True]) == []  # response_nis: NaN documented
    assert screen([nan, 1.0, 2.0, 3, nan, True]) == ["chainage_m"]
    assert screen([1.0, 1.0, -inf, 3, 0.0, True]) == ["state"]
    assert screen([inf, nan, 2.0, 3, 0.0, False]) == ["chainage_m", "state"]
    # finite numbers whose sum overflows are still finite
    assert screen([1.7e308, 1.7e308, 1.7e308, 3, 0.0, True]) == []
    # a checked field after an allowed one (a second run of checked numbers)
    assert screen([1.0, 1.0, 2.0, 3, nan, inf]) == ["healthy"]
    strict = NonfiniteScreen(names, (1, 2, 1, 1, 1), allowed=frozenset())
    assert strict([1.0, nan, 0.0, 3, nan, True]) == ["state", "response_nis"]
    with pytest.raises(ValueError, match="names"):
        NonfiniteScreen(names, (1, 2))
