"""The middleware table (grl/bridge/middleware.py): which middleware a command speaks
(--middleware, RMW_IMPLEMENTATION), the domain (--domain, ROS_DOMAIN_ID), the errors, and
that adding a middleware is one entry: a toy one, registered here, carries a bridge."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest
from bridge_helpers import ROOT, STORE, laser_scan

from grl import GrlError, Runtime
from grl.bridge import MIDDLEWARES, Bridge, Middleware, middleware_for, register
from grl.bridge.middleware import COMMAND_QOS, SENSOR_QOS, Qos, domain_for
from grl.cli import main

TWIST, SCAN = "geometry_msgs/msg/Twist", "sensor_msgs/msg/LaserScan"


@pytest.mark.parametrize(
    "rmw, name",
    [
        ("rmw_cyclonedds_cpp", "dds"),
        ("rmw_fastrtps_cpp", "dds"),
        ("rmw_connextdds", "dds"),
        ("rmw_zenoh_cpp", "rmw_zenoh"),
        ("", "zenoh-bridge"),
        (None, "zenoh-bridge"),
    ],
)
def test_the_middleware_follows_rmw_implementation(rmw, name):
    environ = {} if rmw is None else {"RMW_IMPLEMENTATION": rmw}
    assert middleware_for(None, environ).name == name


def test_middleware_overrides_rmw_implementation():
    environ = {"RMW_IMPLEMENTATION": "rmw_cyclonedds_cpp"}
    assert middleware_for("rmw_zenoh", environ).name == "rmw_zenoh"
    assert middleware_for("zenoh-bridge", environ).name == "zenoh-bridge"


def test_unknown_middlewares_are_clear_errors():
    with pytest.raises(GrlError) as e:
        middleware_for("mqtt", {})
    assert e.value.sentence().startswith(
        "--middleware mqtt: grl speaks zenoh-bridge, rmw_zenoh, dds"
    )
    with pytest.raises(GrlError) as e:
        middleware_for(None, {"RMW_IMPLEMENTATION": "rmw_iceoryx_cpp"})
    assert e.value.sentence().startswith(
        "RMW_IMPLEMENTATION=rmw_iceoryx_cpp is not a middleware grl speaks (it knows rmw_zenoh_cpp, "
    )


def test_the_domain_is_domain_else_ros_domain_id_else_0():
    assert domain_for(None, {}) == 0
    assert domain_for(None, {"ROS_DOMAIN_ID": "7"}) == 7
    assert domain_for(3, {"ROS_DOMAIN_ID": "7"}) == 3
    assert domain_for(None, {"ROS_DOMAIN_ID": " "}) == 0  # set but empty, as rcl takes it
    for arg, environ, text in (
        (None, {"ROS_DOMAIN_ID": "seven"}, "ROS_DOMAIN_ID seven"),
        (None, {"ROS_DOMAIN_ID": "233"}, "ROS_DOMAIN_ID 233"),
        (-1, {}, "--domain -1"),
    ):
        with pytest.raises(GrlError) as e:
            domain_for(arg, environ)
        assert e.value.sentence() == f"{text}: a ROS domain id is a whole number from 0 to 232"


@pytest.mark.parametrize(
    "args, environ, message",
    [
        (
            ["--middleware", "mqtt"],
            {},
            "--middleware mqtt: grl speaks zenoh-bridge, rmw_zenoh, dds",
        ),
        (
            ["--domain", "3"],
            {},
            "--domain means nothing on zenoh-bridge: zenoh-bridge-ros2dds has the domain "
            "of its DDS side (its own -d option)",
        ),
        (
            ["--node-name", "pilot"],
            {},
            "--node-name means nothing on zenoh-bridge: grl is no ROS node there "
            "(zenoh-bridge-ros2dds is)",
        ),
        (
            ["--node-name", "9lives"],
            {"RMW_IMPLEMENTATION": "rmw_zenoh_cpp"},
            "'9lives' is not a ROS 2 node name (letters, digits and _, not starting with a digit)",
        ),
        (
            [],
            {"RMW_IMPLEMENTATION": "rmw_zenoh_cpp", "ROS_DOMAIN_ID": "x"},
            "ROS_DOMAIN_ID x: a ROS domain id is a whole number from 0 to 232",
        ),
        (
            ["--middleware", "dds", "--connect", "tcp/127.0.0.1:7447"],
            {},
            "--connect and --listen mean nothing on dds: it finds its peers",
        ),
    ],
)
@pytest.mark.parametrize("command", [["bridge", "examples/wall-follow.grl"], ["robot"]])
def test_bad_middleware_options_stop_before_any_network(
    command, args, environ, message, monkeypatch, capsys
):
    monkeypatch.chdir(ROOT)
    for name in ("RMW_IMPLEMENTATION", "ROS_DOMAIN_ID"):
        monkeypatch.delenv(name, raising=False)
    for name, value in environ.items():
        monkeypatch.setenv(name, value)
    assert main([*command, *args]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"error: {message}") and err.count("\n") == 1, err


def test_the_repl_takes_the_middleware_with_its_robot(monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    assert main(["repl", "examples/patrol.grl", "--middleware", "rmw_zenoh"]) == 1
    assert (
        capsys.readouterr().err
        == "error: --middleware, --domain and --node-name need --robot PROFILE\n"
    )


# --- adding a middleware is one entry ----------------------------------------------------


class Loopback:
    """A middleware in memory: each topic's messages go to its subscribers, and are kept."""

    name = "loopback"

    def __init__(self, **options: object) -> None:
        self.options = options
        self.callbacks: dict[str, list] = {}
        self.sent: dict[str, list[bytes]] = {}
        self.declared: list[tuple[str, str, str, Qos]] = []
        self.closed = False
        OPENED.append(self)

    def publisher(self, topic: str, msgtype: str, qos: Qos):
        self.declared.append(("publisher", topic, msgtype, qos))
        return _Publisher(self, topic)

    def subscriber(self, topic: str, msgtype: str, qos: Qos, callback):
        self.declared.append(("subscriber", topic, msgtype, qos))
        self.callbacks.setdefault(topic, []).append(callback)
        return _Publisher(self, topic)

    def deliver(self, topic: str, data: bytes) -> None:
        for callback in self.callbacks.get(topic, []):
            callback(data)

    def publishers_of(self, topic: str) -> list[str]:
        return []

    def close(self) -> None:
        self.closed = True


class _Publisher:
    def __init__(self, transport: Loopback, topic: str) -> None:
        self.transport, self.topic = transport, topic

    def put(self, data: bytes) -> None:
        self.transport.sent.setdefault(self.topic, []).append(bytes(data))

    def undeclare(self) -> None:
        pass


OPENED: list[Loopback] = []


@pytest.fixture
def loopback():
    """The loopback middleware, in the table for one test."""
    before = dict(MIDDLEWARES)
    OPENED.clear()
    register(Middleware("loopback", "in memory, for tests", ("rmw_loopback_cpp",), Loopback))
    yield
    MIDDLEWARES.clear()
    MIDDLEWARES.update(before)


def test_a_bridge_runs_on_a_middleware_of_one_entry(loopback):
    assert middleware_for(None, {"RMW_IMPLEMENTATION": "rmw_loopback_cpp"}).name == "loopback"
    rt = Runtime(dt=0.05)
    rt.load(str(ROOT / "examples" / "wall-follow.grl"))
    bridge = Bridge(rt, "turtlebot", [], namespace="robot1", middleware="loopback", domain=4)
    transport = OPENED[-1]
    assert transport.options["domain"] == 4 and transport.options["node_name"] == "grl"
    assert transport.options["namespace"] == "robot1"
    assert transport.declared == [
        ("subscriber", "/robot1/scan", SCAN, SENSOR_QOS),
        ("publisher", "/robot1/cmd_vel", TWIST, COMMAND_QOS),
    ]
    scan = bytes(STORE.serialize_cdr(laser_scan([2.0] * 360), SCAN))
    transport.deliver("/robot1/scan", b"\x00\x01\x00\x00junk")  # counted, not a crash
    transport.deliver("/robot1/scan", scan)
    bridge.step()
    bridge.close()
    twists = [STORE.deserialize_cdr(b, TWIST) for b in transport.sent["/robot1/cmd_vel"]]
    assert (twists[0].linear.x, twists[0].angular.z) == pytest.approx((0.4, -0.8))
    assert (twists[-1].linear.x, twists[-1].angular.z) == (0.0, 0.0)  # the zero on close
    assert transport.closed
    assert bridge.summary()[1].startswith("robot1/scan: 1 messages, 1 malformed")


@pytest.mark.slow  # a wall-clock run of 1.5 s
def test_grl_bridge_runs_on_a_middleware_of_one_entry(loopback, tmp_path, monkeypatch, capsys):
    program = tmp_path / "go.grl"
    program.write_text("(define-output base (rt-vector 0.5 100.0))")
    monkeypatch.setenv("RMW_IMPLEMENTATION", "rmw_loopback_cpp")
    monkeypatch.setenv("ROS_DOMAIN_ID", "9")
    assert main(["bridge", str(program), "--node-name", "pilot", "--seconds", "1.5"]) == 0
    out = capsys.readouterr().out
    assert out.startswith(
        f"bridge: {program} on turtlebot (loopback, domain 9, node /pilot) at 20 Hz\n"
    )
    twists = [STORE.deserialize_cdr(b, TWIST) for b in OPENED[-1].sent["/cmd_vel"]]
    moving = [(t.angular.z, t.linear.x) for t in twists if (t.angular.z, t.linear.x) != (0, 0)]
    assert moving and all(m == pytest.approx((0.5, 0.1)) for m in moving)  # rad/s, m/s
    assert f"commands sent: {len(moving)} to cmd_vel" in out
    assert (twists[-1].angular.z, twists[-1].linear.x) == (0.0, 0.0)  # the zero at the end


def test_a_bad_watch_closes_the_bridge_it_comes_after(loopback, tmp_path, monkeypatch, capsys):
    program = tmp_path / "go.grl"
    program.write_text("(define-output base (rt-vector 0.5 100.0))")
    monkeypatch.setenv("RMW_IMPLEMENTATION", "rmw_loopback_cpp")
    argv = ["bridge", str(program), "--record", str(tmp_path / "run.mcap"), "--watch", "nosuch"]
    assert main([*argv, "--seconds", "1"]) == 1
    assert "error: cannot watch nosuch: no signal has that name" in capsys.readouterr().err
    assert OPENED[-1].closed  # the bridge's transport, not left open behind the error


# --- a middleware that hangs closing does not keep a stopped process alive ---------------

HANGING = """
import sys, threading
sys.path.insert(0, {tests!r})
import grl.bridge.middleware as middleware
from test_middleware import Loopback

class Hanging(Loopback):
    name = "hanging"

    def close(self):  # a library whose shutdown never returns
        threading.Event().wait()

middleware.CLOSE_S = 0.5
middleware.register(middleware.Middleware("hanging", "closes never", (), Hanging))
sys.argv = ["grl", *sys.argv[1:]]
from grl.cli import run
run()
"""


@pytest.mark.slow  # grl processes, each a wall-clock run of 1 s
@pytest.mark.parametrize("command", ["bridge", "robot"])
def test_a_connection_that_never_closes_is_left_behind_and_the_process_ends(command, tmp_path):
    program = tmp_path / "go.grl"
    program.write_text("(define-output base (rt-vector 0.5 100.0))")
    args = [str(program)] if command == "bridge" else []
    script = HANGING.format(tests=str(ROOT / "tests" / "bridge"))
    done = subprocess.run(
        [sys.executable, "-c", script, command, *args, "--middleware", "hanging", "--seconds", "1"],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
    )
    what = "the bridge's connection" if command == "bridge" else "the robot's connection"
    assert f"{what} did not close within 0.5 s (the middleware hangs): left behind" in done.stderr
    assert done.returncode == 0, done.stderr  # the run itself went well: its summary is whole
    if command == "bridge":  # the zero command went before the connection was left
        assert re.search(r"commands sent: \d+ to cmd_vel, zero commands: [1-9]", done.stdout)
    else:
        assert "served " in done.stdout and "collisions: 0" in done.stdout
    assert "Traceback" not in done.stderr
