"""The bridge conversions' table (grl/bridge/conversions.py): every conversion a profile
names is one entry, and an entry added from outside carries a robot's message into a
program like grl's own (docs/architecture.md, "Adding a bridge conversion")."""

from __future__ import annotations

import math
import re

import pytest
from bridge_helpers import ROOT, STORE
from test_middleware import OPENED, loopback  # noqa: F401  (a fixture)

from grl import GrlError, Runtime
from grl.bridge import Bridge, conversions, parse_profile

ODOM = "nav_msgs/msg/Odometry"

PROFILE = """
[inputs.speed]
topic = "odom"
type = "nav_msgs/msg/Odometry"
field = "twist.twist.linear"
convert = "speed"
scale = 1000.0
max = 800.0

[outputs.base]
topic = "cmd_vel"
type = "geometry_msgs/msg/Twist"
fields = { rotation = "angular.z", translation = "linear.x" }
"""


def speed_reader(m, kind, default):
    def read(v):
        return float(conversions.bounded(m, math.hypot(v.x, v.y, v.z) * m.scale + m.offset))

    return read


SPEED = conversions.Conversion(
    "speed",
    "a geometry_msgs/msg/Vector3 as its length",
    "geometry_msgs/msg/Vector3",
    conversions.a_number,
    speed_reader,
)


def odometry(vx: float, vy: float) -> bytes:
    types = STORE.types
    msg = types[ODOM](
        header=types["std_msgs/msg/Header"](
            stamp=types["builtin_interfaces/msg/Time"](sec=0, nanosec=0), frame_id=""
        ),
        child_frame_id="",
        pose=types["geometry_msgs/msg/PoseWithCovariance"](
            pose=types["geometry_msgs/msg/Pose"](
                position=types["geometry_msgs/msg/Point"](x=0.0, y=0.0, z=0.0),
                orientation=types["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
            ),
            covariance=__import__("numpy").zeros(36),
        ),
        twist=types["geometry_msgs/msg/TwistWithCovariance"](
            twist=types["geometry_msgs/msg/Twist"](
                linear=types["geometry_msgs/msg/Vector3"](x=vx, y=vy, z=0.0),
                angular=types["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
            ),
            covariance=__import__("numpy").zeros(36),
        ),
    )
    return bytes(STORE.serialize_cdr(msg, ODOM))


def test_the_table_holds_grl_own_conversions():
    assert list(conversions.CONVERSIONS)[:4] == ["field", "sectors", "yaw", "distance"]
    docs = (ROOT / "docs" / "bridge.md").read_text(encoding="utf-8")
    for name in conversions.CONVERSIONS:  # each has its row in the profiles' table
        assert re.search(rf"^\| `{name}` \|", docs, re.M), name


def test_an_added_conversion_carries_a_message_into_the_program(loopback):  # noqa: F811
    rt = Runtime(dt=0.05)
    rt.eval(
        "(define-input speed 0.0)\n"
        "(define-output base (rt-vector 0.0 (if (> speed 600) 0.0 100.0)))"
    )
    with conversions.added(SPEED):
        profile = parse_profile(PROFILE, "mine.toml")
        with Bridge(rt, profile, [], middleware="loopback") as bridge:
            transport = OPENED[-1]
            transport.deliver("/odom", odometry(0.3, 0.4))
            bridge.step()
            assert rt.value("speed") == 500.0  # the length of (0.3, 0.4) in mm/s
            assert rt.value("base")["translation"] == 100.0
            transport.deliver("/odom", odometry(3.0, 4.0))  # 5000, within max 800
            bridge.step()
            assert rt.value("speed") == 800.0 and rt.value("base")["translation"] == 0.0
    assert "speed" not in conversions.CONVERSIONS


@pytest.mark.parametrize(
    "change, line, message",
    [
        (
            ('field = "twist.twist.linear"', 'field = "pose.pose.position"'),
            5,
            "convert = 'speed' reads a geometry_msgs/msg/Vector3, and pose.pose.position is "
            "a message (geometry_msgs/msg/Point)",
        ),
        (('convert = "speed"', 'convert = "sped"'), 6, "unknown conversion 'sped' (did you "),
    ],
)
def test_a_profile_is_checked_against_the_entry(change, line, message):
    with conversions.added(SPEED):
        with pytest.raises(GrlError) as e:
            parse_profile(PROFILE.replace(*change), "mine.toml")
    assert message in e.value.message and e.value.span.line == line
    assert "speed" in e.value.message  # the listing of conversions names the added one


def test_what_the_program_holds_is_checked_against_the_entry():
    rt = Runtime()
    rt.eval("(define-input speed #f)\n(define-output base (rt-vector 0.0 0.0))")
    with conversions.added(SPEED):
        profile = parse_profile(PROFILE, "mine.toml")
        with pytest.raises(GrlError) as e:
            Bridge(rt, profile, [], middleware="zenoh-bridge")  # refused before any network
    assert e.value.message == (
        "the input speed holds a boolean, but convert = 'speed' gives a number"
    )
    assert e.value.span.line == 6


def test_a_conversion_is_added_once():
    with conversions.added(SPEED):
        with pytest.raises(ValueError, match="conversion speed is already defined"):
            conversions.add(SPEED)
    with pytest.raises(ValueError, match="conversion yaw is already defined"):
        conversions.add(conversions.CONVERSIONS["yaw"])


def test_a_convert_that_is_not_a_name_is_a_clear_error():
    # a TOML array or table here was a TypeError (unhashable) out of the profile's check
    for value in ("[1, 2]", "{ a = 1 }", "3"):
        text = PROFILE.replace('convert = "speed"', f"convert = {value}")
        with pytest.raises(GrlError, match="unknown conversion") as e:
            parse_profile(text, "mine.toml")
        assert e.value.span.line == 6
