"""Robot profiles: the bundled one, and every kind of bad profile refused before anything
runs, at the profile's file:line, with nothing published."""

from __future__ import annotations

import time

import pytest
from bridge_helpers import ROOT, endpoint

from grl import GrlError, Runtime
from grl.bridge import Bridge, bundled, load_profile, parse_profile

BASE = """
[outputs.base]
topic = "cmd_vel"
type = "geometry_msgs/msg/Twist"
fields = { rotation = "angular.z", translation = "linear.x" }
"""


def test_the_bundled_turtlebot_profile():
    assert "turtlebot" in bundled()
    p = load_profile("turtlebot")
    assert p.stale_ms == 500.0
    assert {n: (m.topic, m.msgtype) for n, m in p.inputs.items()} == {
        "sonar": ("scan", "sensor_msgs/msg/LaserScan"),
        "pose-x": ("odom", "nav_msgs/msg/Odometry"),
        "pose-y": ("odom", "nav_msgs/msg/Odometry"),
        "heading": ("odom", "nav_msgs/msg/Odometry"),
        "odometer": ("odom", "nav_msgs/msg/Odometry"),
        "bumper": ("bumper", "std_msgs/msg/Bool"),
    }
    base = p.outputs["base"]
    assert (base.topic, base.msgtype) == ("cmd_vel", "geometry_msgs/msg/Twist")
    assert {k: (".".join(v[0]), v[2]) for k, v in base.parts.items()} == {
        "rotation": ("angular.z", 1.0),
        "translation": ("linear.x", 0.001),
    }


# (profile text, the line of the mistake, words of the message); each starts with a
# newline so that "line 1" is never right by accident
BAD = [
    (
        '\n[inputs.sonar]\ntopic = "scan"\ntype = "sensor_msgs/msg/LaserScam"\n',
        4,
        "unknown message type 'sensor_msgs/msg/LaserScam' (did you mean sensor_msgs/msg/LaserScan?)",
    ),
    (
        '\n[inputs.x]\ntopic = "odom"\ntype = "nav_msgs/msg/Odometry"\nfield = "pose.pose.postion.x"\n',
        5,
        "geometry_msgs/msg/Pose has no field 'postion'",
    ),
    (
        '\n[inputs.x]\ntopic = "odom"\ntype = "nav_msgs/msg/Odometry"\n',
        2,
        "nav_msgs/msg/Odometry is not a one-value message",
    ),
    (
        '\n[inputs.x]\ntopic = "odom"\ntype = "nav_msgs/msg/Odometry"\nfield = "pose.pose"\n',
        5,
        "pose.pose is a message (geometry_msgs/msg/Pose)",
    ),
    (
        '\n[inputs.x]\ntopic = "scan"\ntype = "sensor_msgs/msg/LaserScan"\nconvert = "sector"\n',
        5,
        "unknown conversion 'sector' (did you mean sectors?)",
    ),
    (
        '\n[inputs.x]\ntopic = "odom"\ntype = "nav_msgs/msg/Odometry"\nconvert = "sectors"\n',
        4,
        "reads a sensor_msgs/msg/LaserScan, not a nav_msgs/msg/Odometry",
    ),
    (
        '\n[inputs.x]\ntopic = "odom"\ntype = "nav_msgs/msg/Odometry"\n'
        'field = "pose.pose.position"\nconvert = "yaw"\n',
        5,
        "reads a geometry_msgs/msg/Quaternion",
    ),
    (
        '\n[inputs.b]\ntopic = "bumper"\ntype = "std_msgs/msg/Bool"\nscale = 2\n',
        5,
        "scale applies to numbers",
    ),
    (
        '\n[inputs.b]\ntopic = "bumper"\ntype = "std_msgs/msg/Bool"\nstale_ms = 0\n',
        5,
        "stale_ms must be positive",
    ),
    (
        '\n[inputs.b]\ntopic = "bump er"\ntype = "std_msgs/msg/Bool"\n',
        3,
        "'bump er' is not a ROS 2 topic name",
    ),
    ('\n[inputs.b]\ntype = "std_msgs/msg/Bool"\n', 2, "inputs.b needs a topic"),
    (
        '\n[inputs.b]\ntopic = "b"\ntype = "std_msgs/msg/Bool"\nrate = 3\n',
        5,
        "rate is not a setting of an input",
    ),
    (
        "\nstal_ms = 100\n" + BASE,
        2,
        "stal_ms is not a setting of a profile (did you mean stale_ms?)",
    ),
    (
        "\n" + BASE.replace("angular.z", "angular.w"),
        6,
        "geometry_msgs/msg/Vector3 has no field 'w'",
    ),
    ("\n" + BASE.replace("angular.z", "angular"), 6, "angular is a message"),
    ("\n" + BASE + "scale = { rotaton = 2.0 }\n", 7, "scale names rotaton"),
    (
        '\n[inputs.a]\ntopic = "t"\ntype = "std_msgs/msg/Bool"\n'
        '[inputs.b]\ntopic = "t"\ntype = "std_msgs/msg/Float64"\n',
        7,
        "one topic, one type",
    ),
    (
        '\n[inputs.a]\ntopic = "t"\ntype = "std_msgs/msg/Float64"\nmin = 5\nmax = 1\n',
        5,
        "min 5 is above max 1",
    ),
    ('\nname = "x"\n', 1, "maps no inputs and no outputs"),
    ("\n[inputs.a]\ntopic = [\n", 3, "not TOML"),
]


@pytest.mark.parametrize("text, line, words", BAD)
def test_a_bad_profile_is_refused_at_its_line(text, line, words):
    with pytest.raises(GrlError) as e:
        parse_profile(text, "robot.toml")
    message = e.value.format()
    assert f"robot.toml:{line}:" in message.splitlines()[0]
    assert words in message


# (program, profile lines, the line of the mistake, words): checked against the program
MISFITS = [
    (
        "(define-input sonar 0.0) (define-output base (rt-vector 0.0 sonar))",
        '\n[inputs.sonar]\ntopic = "scan"\ntype = "sensor_msgs/msg/LaserScan"\n'
        'convert = "sectors"\n',
        5,
        "the input sonar holds a number, but convert = 'sectors' gives a vector of numbers",
    ),
    (
        "(define-input sonar (make-vector 16 0.0)) (define-output base (rt-vector 0.0 1.0))",
        '\n[inputs.sonar]\ntopic = "range"\ntype = "std_msgs/msg/Float64"\n',
        2,
        "the input sonar holds a vector of 16 numbers, but std_msgs/msg/Float64 field data gives a number",
    ),
    (
        "(define-input on 0.0) (define-output base (rt-vector 0.0 on))",
        '\n[inputs.on]\ntopic = "on"\ntype = "std_msgs/msg/Bool"\n',
        2,
        "the input on holds a number, but std_msgs/msg/Bool field data gives a boolean",
    ),
    (
        "(define-output base (rt-vector 0.0 1.0))",
        '\n[outputs.base]\ntopic = "cmd_vel"\ntype = "std_msgs/msg/Float64"\n',
        2,
        "the output base is a group of rotation, translation",
    ),
    (
        "(define-output base (rt-vector 0.0 1.0))",
        '\n[outputs.base]\ntopic = "cmd_vel"\ntype = "geometry_msgs/msg/Twist"\n'
        'fields = { rotation = "angular.z" }\n',
        5,
        "fields does not map base's field translation",
    ),
    (
        "(define-output base (rt-vector 0.0 1.0))",
        '\n[outputs.base]\ntopic = "cmd_vel"\ntype = "geometry_msgs/msg/Twist"\n'
        'fields = { rotation = "angular.z", translation = "linear.x", speed = "linear.y" }\n',
        5,
        "the output base has no field speed",
    ),
    (
        "(define-output go #t) (define-output base (rt-vector 0.0 1.0))",
        '\n[outputs.go]\ntopic = "go"\ntype = "std_msgs/msg/Float64"\n',
        2,
        "std_msgs/msg/Float64 field data is a number (float64): it cannot carry go, a boolean",
    ),
    (
        "(define-output base (rt-vector 0.0 1.0))",
        '\n[inputs.base]\ntopic = "b"\ntype = "std_msgs/msg/Float64"\n' + BASE,
        2,
        "the profile maps base as an input, but the program defines it as an output",
    ),
    (
        "(define-input sonar 0.0) (define-output base (rt-vector 0.0 sonar))",
        '\n[inputs.sonr]\ntopic = "b"\ntype = "std_msgs/msg/Float64"\n' + BASE,
        2,
        "the program has no input sonr (did you mean sonar?)",
    ),
    (
        "(define-output motors (rt-vector 0.0 1.0))",
        "\n" + BASE,
        1,
        "the program defines none of the outputs of the profile",
    ),
]


@pytest.mark.parametrize("program, text, line, words", MISFITS)
def test_a_profile_that_does_not_fit_the_program_is_refused(program, text, line, words, tmp_path):
    rt = Runtime()
    rt.eval(program)
    profile = parse_profile(text, "robot.toml")
    with pytest.raises(GrlError) as e:
        Bridge(rt, profile, {"connect": []}).close()  # refused before a session opens
    message = e.value.format()
    if line > 1:
        assert f"robot.toml:{line}:" in message.splitlines()[0]
    assert words in message


@pytest.mark.slow
def test_a_bad_profile_on_the_command_line_publishes_nothing(tmp_path, grl, peer):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        (ROOT / "grl" / "bridge" / "profiles" / "turtlebot.toml")
        .read_text()
        .replace('field = "pose.pose.position.y"', 'field = "pose.pose.position.q"')
    )
    ep = endpoint()
    p = peer(listen=ep)
    p.record("**")
    bridge = grl("bridge", "examples/wall-follow.grl", "--robot", str(bad), "--connect", ep)
    assert bridge.finish() == 1
    line = bad.read_text().splitlines().index('field = "pose.pose.position.q"') + 1
    assert bridge.stderr.startswith(
        f"{bad}:{line}:1: error: geometry_msgs/msg/Point has no field 'q' (its fields: x, y, z)"
    )
    assert "Traceback" not in bridge.stderr
    time.sleep(0.5)
    assert p.received == {}


@pytest.mark.slow
@pytest.mark.parametrize(
    "args, words",
    [
        (["--robot", "turtlebat"], "no robot profile 'turtlebat'"),
        (["--connect", "localhost"], "'localhost' is not a Zenoh endpoint"),
        (["--hz", "0"], "--hz must be positive"),
    ],
)
def test_bad_arguments_are_one_clear_error(args, words, grl):
    bridge = grl("bridge", "examples/wall-follow.grl", *args)
    assert bridge.finish() == 1
    assert words in bridge.stderr
    assert "Traceback" not in bridge.stderr
