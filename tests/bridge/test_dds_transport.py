"""The dds middleware's Transport (grl/bridge/dds.py) against plain cyclonedds peers.

The peers (tests/bridge/dds_peers.py) declare the ROS 2 types by hand, as a ROS 2 node's
middleware has them; grl's side generates its own from rosbags. Everything on loopback
(tests/conftest.py's CYCLONEDDS_URI), every participant closed at the end of its test.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("cyclonedds")  # the ros extra; the test extra installs it

from dds_peers import (
    Bool,
    Header,
    LaserScan,
    Time,
    Twist,
    Vector3,
    discovery_types,
    matched,
    ros_qos,
    wait_for,
)

from grl.bridge import dds, messages
from grl.bridge.middleware import COMMAND_QOS, SENSOR_QOS, middleware_for
from grl.errors import GrlError

pytestmark = pytest.mark.slow  # DDS participants open sockets (on 127.0.0.1)

TWIST = "geometry_msgs/msg/Twist"
ROOT = Path(__file__).resolve().parents[2]


def twist(x: float = 0.0, turn: float = 0.0) -> Twist:
    return Twist(Vector3(x, 0.0, 0.0), Vector3(0.0, 0.0, turn))


def test_the_entry_is_in_the_table():
    entry = middleware_for("dds", {})
    assert entry.name == "dds"
    assert middleware_for(None, {"RMW_IMPLEMENTATION": "rmw_cyclonedds_cpp"}) is entry
    assert middleware_for(None, {"RMW_IMPLEMENTATION": "rmw_fastrtps_cpp"}) is entry


def test_topic_and_node_names_as_ros_2_maps_them():
    assert dds.dds_topic("/cmd_vel") == "rt/cmd_vel"
    assert dds.dds_topic("/robot1/cmd_vel") == "rt/robot1/cmd_vel"
    assert dds.node_namespace("") == "/" and dds.node_namespace("robot1") == "/robot1"
    assert dds.distro_for(None, {}) == "jazzy"
    assert dds.distro_for(None, {"ROS_DISTRO": "humble"}) == "humble"
    assert dds.distro_for("kilted", {"ROS_DISTRO": "humble"}) == "kilted"


def test_a_command_reaches_a_ros_node_and_back(open_dds, dds_peer):
    grl = open_dds()
    p = dds_peer()
    robot_side = p.reader("rt/cmd_vel", Twist, ros_qos(reliable=True, depth=10))
    out = grl.publisher("/cmd_vel", TWIST, COMMAND_QOS)
    assert wait_for(lambda: matched(robot_side))
    m = messages.new_message(TWIST)
    m.linear.x, m.angular.z = 0.25, -0.5
    out.put(messages.encode(m, TWIST))
    got = wait_for(lambda: robot_side.take(N=10))
    assert [(s.linear.x, s.angular.z) for s in got] == [(0.25, -0.5)]

    heard: list[bytes] = []
    grl.subscriber("/echo", TWIST, COMMAND_QOS, heard.append)
    w = p.writer("rt/echo", Twist)
    assert wait_for(lambda: matched(w))
    w.write(twist(1.5, 0.75))
    assert wait_for(lambda: heard)
    back = messages.decode(heard[0], TWIST)
    assert (back.linear.x, back.angular.z) == (1.5, 0.75)
    assert heard[0] == twist(1.5, 0.75).serialize()  # the bytes on the wire, untouched


def test_a_namespace_is_part_of_the_dds_topic(open_dds, dds_peer):
    grl = open_dds(namespace="robot1")
    p = dds_peer()
    r = p.reader("rt/robot1/cmd_vel", Twist)
    grl.publisher("/robot1/cmd_vel", TWIST, COMMAND_QOS)
    assert wait_for(lambda: matched(r))


def test_a_short_message_is_padded_as_dds_pads_it(open_dds, dds_peer):
    grl = open_dds()
    p = dds_peer()
    r = p.reader("rt/bumper", Bool)
    out = grl.publisher("/bumper", "std_msgs/msg/Bool", COMMAND_QOS)
    assert wait_for(lambda: matched(r))
    m = messages.new_message("std_msgs/msg/Bool")
    m.data = True
    out.put(messages.encode(m, "std_msgs/msg/Bool"))  # 5 bytes: header and one
    got = wait_for(lambda: r.take(N=10))
    assert [s.data for s in got] == [True]


def test_sensor_qos_hears_a_best_effort_lidar_and_a_reliable_reader_does_not(open_dds, dds_peer):
    grl = open_dds()
    p = dds_peer()
    lidar = p.writer("rt/scan", LaserScan, ros_qos(reliable=False, depth=5))
    strict: list[bytes] = []
    grl.subscriber("/scan", "sensor_msgs/msg/LaserScan", COMMAND_QOS, strict.append)
    heard: list[bytes] = []
    grl.subscriber("/scan", "sensor_msgs/msg/LaserScan", SENSOR_QOS, heard.append)
    assert wait_for(lambda: matched(lidar))
    scan = LaserScan(Header(Time(1, 2), "base_scan"), 0, 6.28, 0.0175, 0, 0.1, 0.12, 3.5, [], [])
    scan.ranges = [1.0, 2.0, float("inf")]
    wait_for(lambda: lidar.write(scan) or heard, seconds=5, every=0.1)
    assert messages.decode(heard[0], "sensor_msgs/msg/LaserScan").ranges.tolist() == [
        1.0,
        2.0,
        float("inf"),
    ]
    # the reliable reader was there first: the lidar matched only the best-effort one
    assert matched(lidar) == 1 and not strict


def test_grl_s_node_and_endpoints_are_on_ros_discovery_info(open_dds, dds_peer):
    grl = open_dds(node_name="pilot", namespace="robot1")
    out = grl.publisher("/robot1/cmd_vel", TWIST, COMMAND_QOS)
    sub = grl.subscriber("/robot1/scan", "sensor_msgs/msg/LaserScan", SENSOR_QOS, print)
    gid, _, info = discovery_types(16)  # jazzy, the default
    p = dds_peer()
    ros = p.reader("ros_discovery_info", info, ros_qos(depth=100, transient_local=True))

    def grl_info():
        for s in ros.take(N=20):
            if bytes(s.gid.data) == grl.participant.guid.bytes:
                return s

    s = wait_for(grl_info)
    assert s is not None, "grl's participant never announced itself"
    [node] = s.node_entities_info_seq
    assert (node.node_namespace, node.node_name) == ("/robot1", "pilot")
    assert [bytes(g.data) for g in node.writer_gid_seq] == [out.writer.guid.bytes]
    assert [bytes(g.data) for g in node.reader_gid_seq] == [sub.reader.guid.bytes]
    # a late joiner (as `ros2 node list` is) gets the last one: transient-local
    late = p.reader("ros_discovery_info", info, ros_qos(depth=100, transient_local=True))
    again = wait_for(lambda: [x for x in late.take(N=20) if x.gid == s.gid])
    assert again and again[-1].node_entities_info_seq == s.node_entities_info_seq
    del gid


def test_humble_s_gid_holds_24_bytes(open_dds, dds_peer):
    grl = open_dds(distro="humble")
    _, _, info = discovery_types(24)
    p = dds_peer()
    ros = p.reader("ros_discovery_info", info, ros_qos(depth=100, transient_local=True))
    got = wait_for(lambda: [s for s in ros.take(N=20) if s.node_entities_info_seq])
    assert got, "no 24-byte ParticipantEntitiesInfo from grl"
    assert bytes(got[-1].gid.data) == grl.participant.guid.bytes + bytes(8)
    assert got[-1].node_entities_info_seq[0].node_name == "grl"


def test_publishers_of_names_other_nodes_writers(open_dds, dds_peer):
    grl = open_dds()
    grl.publisher("/cmd_vel", TWIST, COMMAND_QOS)  # its own writer is not another's
    assert wait_for(lambda: grl.publishers_of("/cmd_vel"), seconds=1) == []
    p = dds_peer()
    teleop = p.writer("rt/cmd_vel", Twist)
    anonymous = wait_for(lambda: grl.publishers_of("/cmd_vel"))
    assert anonymous == [f"a DDS writer of participant {p.participant.guid}"]
    # the peer says which node its writer belongs to, as an rmw does
    gid, node, info = discovery_types(16)
    w = p.writer("ros_discovery_info", info, ros_qos(depth=1, transient_local=True))
    w.write(
        info(
            gid(list(p.participant.guid.bytes)),
            [node("/", "teleop", [], [gid(list(teleop.guid.bytes))])],
        )
    )
    assert wait_for(lambda: grl.publishers_of("/cmd_vel") == ["/teleop"])
    assert "/teleop" in grl.nodes()
    assert grl.publishers_of("/scan") == []
    p.entities.remove(teleop)
    teleop.__del__()
    assert wait_for(lambda: grl.publishers_of("/cmd_vel") == [])


def test_a_callback_s_exception_is_counted_never_raised_into_dds(open_dds, dds_peer):
    from cyclonedds._clayer import ddspy_write

    grl = open_dds()
    heard, bad = [], []

    def drive(data: bytes) -> None:
        m = messages.decode(data, TWIST)
        if m.linear.x != m.linear.x:
            bad.append(m)
            raise GrlError("not finite")  # a host's own check; it stays in the transport
        heard.append(m)

    s = grl.subscriber("/cmd_vel", TWIST, COMMAND_QOS, drive)
    p = dds_peer()
    w = p.writer("rt/cmd_vel", Twist)
    assert wait_for(lambda: matched(w))
    # bytes that are no Twist never reach the wire: DDS checks CDR against the type
    assert ddspy_write(w._ref, b"\x00\x01\x00\x00garbage!") < 0
    w.write(twist(float("nan")))
    w.write(twist(0.5))
    assert wait_for(lambda: heard)
    assert heard[0].linear.x == 0.5 and len(bad) == 1 and s.failed == 1


def test_a_message_dds_refuses_is_counted_and_reported_once(open_dds):
    told: list[str] = []
    grl = open_dds(report=told.append)
    out = grl.publisher("/cmd_vel", TWIST, COMMAND_QOS)
    out.put(b"\x00\x01\x00\x00short")
    out.put(b"\x00\x01\x00\x00short")
    assert out.failed == 2
    assert len(told) == 1 and told[0].startswith("/cmd_vel: DDS did not take a message")
    m = messages.new_message(TWIST)
    out.put(messages.encode(m, TWIST))
    assert out.failed == 2


def test_dds_needs_no_endpoints_and_checks_names(domain):
    with pytest.raises(GrlError, match="--connect and --listen are Zenoh endpoints"):
        dds.open_transport(domain=domain, connect=["tcp/127.0.0.1:7447"])
    with pytest.raises(GrlError, match="not a ROS 2 node name"):
        dds.open_transport(domain=domain, node_name="9lives")


def test_close_closes(open_dds):
    grl = open_dds()
    grl.close()
    grl.close()
    with pytest.raises(GrlError, match="the DDS transport is closed"):
        grl.publisher("/cmd_vel", TWIST, COMMAND_QOS)


def run_grl(*args: str, env: dict | None = None, block: str = "") -> subprocess.CompletedProcess:
    """`grl ARGS` in a subprocess (with the module `block` made unimportable)."""
    code = (
        f"import sys; sys.modules[{block!r}] = None\n" if block else "import sys\n"
    ) + "from grl.cli import main\nsys.exit(main(sys.argv[1:]))"
    return subprocess.run(
        [sys.executable, "-c", code, *args],
        capture_output=True,
        text=True,
        timeout=60,
        env={**os.environ, **(env or {})},
        cwd=ROOT,
    )


def test_without_cyclonedds_dds_says_how_to_install_it(domain):
    ran = run_grl(
        "bridge", "examples/wall-follow.grl", "--middleware", "dds", "--domain", str(domain),
        block="cyclonedds",
    )  # fmt: skip
    assert ran.returncode == 1
    assert ran.stderr == (
        "error: the DDS middleware needs the ros extra: pip install 'grl[ros]' (cyclonedds)\n"
    )


def test_a_configuration_cyclone_refuses_is_a_one_line_error(domain):
    # the suite's loopback configuration with one bad value: Cyclone DDS makes no participant
    bad = os.environ["CYCLONEDDS_URI"].replace(
        "<ParticipantIndex>auto</ParticipantIndex>", "<ParticipantIndex>bogus</ParticipantIndex>"
    )
    assert bad != os.environ["CYCLONEDDS_URI"]
    ran = run_grl(
        "robot", "--middleware", "dds", "--domain", str(domain), "--seconds", "1",
        env={"CYCLONEDDS_URI": bad},
    )  # fmt: skip
    assert ran.returncode == 1
    assert ran.stderr.splitlines()[-1] == (
        f"error: cannot join DDS domain {domain}: Cyclone DDS refused (code -1; "
        "is CYCLONEDDS_URI right? Cyclone DDS says why just above)"
    )
    assert "ParticipantIndex" in ran.stderr and "Traceback" not in ran.stderr
