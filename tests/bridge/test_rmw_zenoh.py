"""grl on rmw_zenoh (`--middleware rmw_zenoh`) against ROS 2 nodes written here directly with
zenoh, struct and rosbags, following rmw_zenoh_cpp's formats (not grl's code): data keys
`<domain>/<name>/<DDS type>/<RIHS01 hash>`, the liveliness tokens of the ROS graph, the
33-byte attachment. Each test's hub is a test node listening on a free loopback port (as a
router would be); everything connects there, multicast scouting off."""

from __future__ import annotations

import itertools
import json
import os
import re
import struct
import threading
import time

import numpy as np
import pexpect
import pytest
import zenoh
import zenoh.ext as zext
from bridge_helpers import ROOT, STORE, endpoint, is_zero, laser_scan

from grl import GrlError, Runtime
from grl.bridge import Bridge, open_transport
from grl.bridge.middleware import Qos
from grl.bridge.xxh3 import gid as xxh3_gid

pytestmark = pytest.mark.slow

TWIST, SCAN = "geometry_msgs/msg/Twist", "sensor_msgs/msg/LaserScan"
# REP-2016 hashes of the types (as ROS 2 Jazzy's rosidl computes them)
TWIST_HASH = "RIHS01_9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a"
SCAN_HASH = "RIHS01_64c191398013af96509d518dac71d5164f9382553fce5c1f8cca5be7924bd828"
ODOM_HASH = "RIHS01_3cc97dc7fb7502f8714462c526d369e35b603cfc34d946e3f2eda2766dfec6e0"
TWIST_DDS, SCAN_DDS = "geometry_msgs::msg::dds_::Twist_", "sensor_msgs::msg::dds_::LaserScan_"
DEFAULT_QOS, SENSOR_QOS = "::,10:,:,:,,", "2::,5:,:,:,,"  # ROS's default and sensor data QoS


class Node:
    """A ROS 2 node as rmw_zenoh_cpp makes one: a Zenoh peer (listening, if `listen`, as a
    router's stand-in), its samples with the 33-byte attachment, the graph's tokens seen."""

    def __init__(self, listen: str | None = None, connect: str | None = None) -> None:
        config = zenoh.Config()
        config.insert_json5("mode", '"peer"')
        config.insert_json5("listen/endpoints", json.dumps([listen or "tcp/127.0.0.1:0"]))
        config.insert_json5("connect/endpoints", json.dumps([connect] if connect else []))
        config.insert_json5("scouting/multicast/enabled", "false")
        self.session = zenoh.open(config)
        self.zid = str(self.session.info.zid())
        self.gid = os.urandom(16)
        self.sequence = itertools.count(1)
        self.tokens: dict[str, bool] = {}  # every token key seen -> alive
        self.samples: dict[str, list] = {}  # strict subscriptions: key -> [(seq, ts, gid, cdr)]
        self.dropped = 0  # samples a strict subscriber dropped (no 33-byte attachment)
        self._lock = threading.Lock()
        self._keep = [
            self.session.liveliness().declare_subscriber("@ros2_lv/**", self._token, history=True)
        ]

    def _token(self, sample) -> None:
        with self._lock:
            self.tokens[str(sample.key_expr)] = sample.kind == zenoh.SampleKind.PUT

    def alive(self, pattern: str) -> list[re.Match]:
        with self._lock:
            keys = [k for k, up in self.tokens.items() if up]
        return [m for k in keys if (m := re.fullmatch(pattern, k))]

    def wait_token(self, pattern: str, timeout: float = 15.0) -> re.Match:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if found := self.alive(pattern):
                return found[0]
            time.sleep(0.05)
        raise AssertionError(f"no token {pattern} among {sorted(self.tokens)}")

    def publish(self, key: str, message, msgtype: str, attach: bool = True) -> None:
        data = bytes(STORE.serialize_cdr(message, msgtype))
        self.publish_raw(key, data, self.attachment() if attach else None)

    def publish_raw(self, key: str, data: bytes, attachment: bytes | None) -> None:
        self.session.put(key, data, attachment=attachment)

    def attachment(self) -> bytes:
        return struct.pack("<qqB", next(self.sequence), time.time_ns(), 16) + self.gid

    def subscribe_strict(self, key: str, gid: int = 16) -> None:
        """As rmw_zenoh's subscription: a sample without a well-formed attachment is dropped
        (the GID's length is RMW_GID_STORAGE_SIZE: 16, or Humble's 24)."""

        def got(sample) -> None:
            extra = sample.attachment
            raw = b"" if extra is None else bytes(extra.to_bytes())
            with self._lock:
                if len(raw) != 17 + gid or raw[16] != gid:
                    self.dropped += 1
                    return
                seq, ts = struct.unpack_from("<qq", raw)
                cdr = bytes(sample.payload.to_bytes())
                self.samples.setdefault(key, []).append((seq, ts, raw[17:], cdr))

        self._keep.append(self.session.declare_subscriber(key, got))

    def received(self, key: str) -> list:
        with self._lock:
            return list(self.samples.get(key, []))

    def token(self, key: str) -> None:
        self._keep.append(self.session.liveliness().declare_token(key))

    def close(self) -> None:
        for k in self._keep:
            k.undeclare()
        self.session.close()


@pytest.fixture(autouse=True)
def no_ros_environment(monkeypatch):
    """The shell's ROS 2 settings do not steer these tests (each sets what it tests)."""
    for name in ("RMW_IMPLEMENTATION", "ROS_DOMAIN_ID", "ROS_DISTRO"):
        monkeypatch.delenv(name, raising=False)


@pytest.fixture
def hub():
    made: list[Node] = []
    ep = endpoint()
    node = Node(listen=ep)
    node.endpoint = ep
    made.append(node)
    yield node
    for n in made:
        n.close()


def wall_follower() -> Runtime:
    rt = Runtime(dt=0.05)
    rt.load(str(ROOT / "examples" / "wall-follow.grl"))
    return rt


def drive(bridge: Bridge, hub: Node, scan_key: str, until, attach: bool = True, timeout=15.0):
    """Publish a wall 1.8 m from the rim all round and step the bridge until `until()`."""
    scan = laser_scan([2.0] * 360)
    end = time.monotonic() + timeout
    while not until():
        assert time.monotonic() < end, "the bridge never drove"
        hub.publish(scan_key, scan, SCAN, attach=attach)
        time.sleep(0.05)
        bridge.step()


def node_bridge(hub: Node, **options) -> Bridge:
    """The wall follower bridged on rmw_zenoh to the hub."""
    connect = {"connect": [hub.endpoint]}
    return Bridge(
        wall_follower(), "turtlebot", connect, middleware="rmw_zenoh", wait=True, **options
    )


def eventually(test, timeout: float = 15.0) -> None:
    end = time.monotonic() + timeout
    while not test():
        assert time.monotonic() < end, "never came true"
        time.sleep(0.05)


def twists(hub: Node, key: str) -> list:
    return [STORE.deserialize_cdr(cdr, TWIST) for *_, cdr in hub.received(key)]


def test_grl_is_a_node_whose_commands_carry_rmw_zenohs_attachment(hub):
    cmd_key = f"0/robot1/cmd_vel/{TWIST_DDS}/{TWIST_HASH}"
    hub.subscribe_strict(cmd_key)
    bridge = node_bridge(hub, namespace="robot1")
    try:
        # the ROS graph: grl's node, a subscription to scan, a publisher of cmd_vel
        node = hub.wait_token(r"@ros2_lv/0/([0-9a-f]+)/(\d+)/(\d+)/NN/%/%robot1/grl")
        zid, nid = node.group(1), node.group(2)
        assert node.group(3) == nid
        assert zid in {str(z) for z in hub.session.info.peers_zid()}  # grl's own session
        ms = hub.wait_token(
            rf"@ros2_lv/0/{zid}/{nid}/(\d+)/MS/%/%robot1/grl/%robot1%scan/{SCAN_DDS}/"
            rf"{SCAN_HASH}/{re.escape(SENSOR_QOS)}"
        )
        mp = hub.wait_token(
            rf"@ros2_lv/0/{zid}/{nid}/(\d+)/MP/%/%robot1/grl/%robot1%cmd_vel/{TWIST_DDS}/"
            rf"{TWIST_HASH}/{re.escape(DEFAULT_QOS)}"
        )
        assert len({nid, ms.group(1), mp.group(1)}) == 3  # an id each, as rmw_zenoh's
        drive(
            bridge,
            hub,
            f"0/robot1/scan/{SCAN_DDS}/{SCAN_HASH}",
            lambda: any(not is_zero(t) for t in twists(hub, cmd_key)),
        )
    finally:
        bridge.close()
    # the wall follower: right = 1800 mm, too far from its 400 mm, so it steers right
    moving = [t for t in twists(hub, cmd_key) if not is_zero(t)]
    assert moving[-1].linear.x == pytest.approx(0.4) and moving[-1].angular.z == pytest.approx(-0.8)
    # the zero command on close, the last to arrive (it may still be on its way)
    eventually(lambda: is_zero(twists(hub, cmd_key)[-1]))
    got = hub.received(cmd_key)
    assert hub.dropped == 0  # a strict rmw_zenoh subscriber takes every sample grl sends
    assert [seq for seq, *_ in got] == list(range(1, len(got) + 1))  # from 1, none skipped
    assert all(abs(ts - time.time_ns()) < 60e9 for _, ts, _, _ in got)  # ns since the epoch
    assert {gid for _, _, gid, _ in got} == {xxh3_gid(mp.group(0))}  # its token key's XXH3
    eventually(lambda: not hub.alive(rf"@ros2_lv/0/{zid}/.*"))  # closed: gone from the graph


def test_on_humble_grl_writes_humbles_keys_tokens_and_attachments(hub, monkeypatch):
    """Humble's rmw_zenoh has no type hashes (TypeHashNotSupported) and 24-byte GIDs."""
    monkeypatch.setenv("ROS_DISTRO", "humble")
    cmd_key = f"0/cmd_vel/{TWIST_DDS}/TypeHashNotSupported"
    hub.subscribe_strict(cmd_key, gid=24)
    bridge = node_bridge(hub)
    try:
        hub.wait_token(
            rf"@ros2_lv/0/\w+/\d+/\d+/MP/%/%/grl/%cmd_vel/{TWIST_DDS}/TypeHashNotSupported/"
            + re.escape(DEFAULT_QOS)
        )
        bridge.zero()
        eventually(lambda: hub.received(cmd_key))
    finally:
        bridge.close()
    assert hub.dropped == 0
    gid = hub.received(cmd_key)[0][2]
    assert len(gid) == 24 and gid[16:] == bytes(8)  # a 16-byte hash, then zeros


def test_samples_with_another_distributions_hash_or_no_attachment_are_read(hub):
    notes: list[str] = []
    bridge = node_bridge(hub, report=notes.append)
    cmd_key = f"0/cmd_vel/{TWIST_DDS}/{TWIST_HASH}"
    hub.subscribe_strict(cmd_key)
    try:
        hub.wait_token(rf"@ros2_lv/0/\w+/\d+/\d+/MS/%/%/grl/%scan/{SCAN_DDS}/.*")
        # Humble's rmw_zenoh has no type hashes; and no attachment on these samples
        drive(
            bridge,
            hub,
            f"0/scan/{SCAN_DDS}/TypeHashNotSupported",
            lambda: any(not is_zero(t) for t in twists(hub, cmd_key)),
            attach=False,
        )
    finally:
        bridge.close()
    assert bridge.rt.value("right") == pytest.approx(1800.0, abs=1e-3)
    told = [n for n in notes if "type hash" in n]
    assert told == [
        f"scan: the publisher's type hash TypeHashNotSupported is not grl's {SCAN_HASH} "
        f"(another ROS 2 distribution?): read as {SCAN}"
    ]
    line = next(x for x in bridge.summary() if x.startswith("scan:"))
    assert re.match(r"scan: \d+ messages, 0 malformed", line), line


def test_malformed_samples_and_tokens_are_counted_never_a_crash(hub):
    notes: list[str] = []
    bridge = node_bridge(hub, report=notes.append)
    scan_key = f"0/scan/{SCAN_DDS}/{SCAN_HASH}"
    cmd_key = f"0/cmd_vel/{TWIST_DDS}/{TWIST_HASH}"
    hub.subscribe_strict(cmd_key)
    try:
        hub.wait_token(r"@ros2_lv/0/\w+/\d+/\d+/MS/%/%/grl/%scan/.*")
        for token in (  # not rmw_zenoh's: the graph leaves them out
            "@ros2_lv/0/zz/0/0/XX/%/%/odd",
            "@ros2_lv/0/zz/0/1/MP/%/%/odd/%cmd_vel",
            f"@ros2_lv/0/zz/0/2/MP/%/%/odd/%cmd_vel/{TWIST_DDS}/{TWIST_HASH}/not-a-qos",
        ):
            hub.token(token)
        for data, extra in (
            (b"", hub.attachment()),  # empty
            (b"\x00\x01\x00\x00garbage", hub.attachment()),  # CDR of nothing
            (bytes(STORE.serialize_cdr(laser_scan([2.0] * 360), SCAN))[:-7], None),  # cut
            (bytes(STORE.serialize_cdr(laser_scan([2.0] * 360), SCAN)), b"\x01\x02"),  # attachment
        ):
            hub.publish_raw(scan_key, data, extra)
        drive(bridge, hub, scan_key, lambda: any(not is_zero(t) for t in twists(hub, cmd_key)))
        eventually(lambda: bridge.transport.malformed_tokens == 3)
        assert bridge.transport.publishers_of("/cmd_vel") == []  # the odd ones publish nothing
        assert bridge.transport.bad_attachment == 1 and bridge.transport.without_attachment >= 1
    finally:
        bridge.close()
    line = next(x for x in bridge.summary() if x.startswith("scan:"))
    assert re.match(r"scan: \d+ messages, 3 malformed", line), line
    assert sum("a malformed message" in n for n in notes) == 1


def test_another_nodes_publisher_is_another_commander(hub):
    hub.token(f"@ros2_lv/0/{hub.zid}/0/0/NN/%/%/teleop")
    hub.token(
        f"@ros2_lv/0/{hub.zid}/0/3/MP/%/%/teleop/%cmd_vel/{TWIST_DDS}/{TWIST_HASH}/{DEFAULT_QOS}"
    )
    with pytest.raises(GrlError) as e:
        node_bridge(hub)
    assert e.value.sentence().startswith(
        f"cmd_vel: another commander already drives the robot: /teleop (zenoh session {hub.zid[:8]})"
    )


def test_publishers_of_follows_other_nodes_mp_tokens(hub):
    transport = open_transport("rmw_zenoh", connect=[hub.endpoint], wait=lambda text: None)
    try:
        teleop = hub.session.liveliness().declare_token(
            f"@ros2_lv/0/{hub.zid}/0/7/MP/%/%robot1/teleop/%robot1%cmd_vel/{TWIST_DDS}/"
            f"{TWIST_HASH}/{DEFAULT_QOS}"
        )
        others = [f"/robot1/teleop (zenoh session {hub.zid[:8]})"]
        eventually(lambda: transport.publishers_of("/robot1/cmd_vel") == others)
        assert transport.publishers_of("/cmd_vel") == []  # another topic
        ours = transport.publisher("/robot1/cmd_vel", TWIST, Qos())  # grl's own: not another's
        hub.wait_token(rf"@ros2_lv/0/{transport.zid}/0/\d+/MP/%/%/grl/%robot1%cmd_vel/.*")
        assert transport.publishers_of("/robot1/cmd_vel") == others
        teleop.undeclare()
        eventually(lambda: transport.publishers_of("/robot1/cmd_vel") == [])
        ours.undeclare()
    finally:
        transport.close()


def test_a_transient_local_publisher_reaches_a_late_subscriber(hub):
    """As rmw_zenoh's TRANSIENT_LOCAL: zenoh-ext's advanced publisher keeps `depth` samples
    for subscriptions that come later (here one written with zenoh.ext directly)."""
    transport = open_transport("rmw_zenoh", connect=[hub.endpoint], wait=lambda text: None)
    try:
        latched = transport.publisher("/map_name", "std_msgs/msg/String", Qos(True, True, 1))
        hub.wait_token(
            rf"@ros2_lv/0/{transport.zid}/0/\d+/MP/%/%/grl/%map_name/std_msgs::msg::dds_::String_/"
            + r"RIHS01_\w+/"
            + re.escape(":1:,1:,:,:,,")
        )
        message = STORE.types["std_msgs/msg/String"](data="corridor")
        latched.put(bytes(STORE.serialize_cdr(message, "std_msgs/msg/String")))
        late: list = []
        subscriber = zext.declare_advanced_subscriber(
            hub.session,
            "0/map_name/std_msgs::msg::dds_::String_/*",
            lambda sample: late.append(sample),
            history=zext.HistoryConfig(detect_late_publishers=True, max_samples=1),
            subscriber_detection=True,
        )
        eventually(lambda: late)
        assert (
            STORE.deserialize_cdr(bytes(late[0].payload.to_bytes()), "std_msgs/msg/String").data
            == "corridor"
        )
        assert len(late[0].attachment.to_bytes()) == 33
        subscriber.undeclare()
    finally:
        transport.close()


def summary_number(text: str, label: str) -> float:
    m = re.search(rf"{label}: (-?[\d.]+)", text)
    assert m, text
    return float(m.group(1))


def test_the_wall_follower_drives_the_served_corridor_on_rmw_zenoh(grl, hub):
    """grl robot and grl bridge as processes, each a node on the hub, 30 s: no collision."""
    robot = grl(
        "robot", "--world", "corridor", "--middleware", "rmw_zenoh", "--connect", hub.endpoint
    )
    line = robot.wait_for("robot:")
    assert f"(rmw_zenoh, domain 0, node /grl_robot, connect {hub.endpoint})" in line
    zid = hub.wait_token(r"@ros2_lv/0/(\w+)/\d+/\d+/NN/%/%/grl_robot").group(1)
    for kind, topic, dds, hash_, qos in (  # a TurtleBot driver's topics and QoS
        ("MP", "scan", SCAN_DDS, SCAN_HASH, SENSOR_QOS),
        ("MP", "odom", "nav_msgs::msg::dds_::Odometry_", ODOM_HASH, DEFAULT_QOS),
        ("MP", "bumper", "std_msgs::msg::dds_::Bool_", r"RIHS01_\w+", SENSOR_QOS),
        ("MS", "cmd_vel", TWIST_DDS, TWIST_HASH, DEFAULT_QOS),
    ):
        hub.wait_token(
            rf"@ros2_lv/0/{zid}/\d+/\d+/{kind}/%/%/grl_robot/%{topic}/{dds}/{hash_}/{re.escape(qos)}"
        )
    odom_key = f"0/odom/nav_msgs::msg::dds_::Odometry_/{ODOM_HASH}"
    hub.subscribe_strict(odom_key)
    bridge = grl(
        "bridge",
        "examples/wall-follow.grl",
        "--middleware",
        "rmw_zenoh",
        "--connect",
        hub.endpoint,
        "--seconds",
        "30",
    )
    assert bridge.finish(timeout=90) == 0, bridge.stderr
    assert robot.finish(interrupt=True) == 0, robot.stderr
    assert summary_number(robot.stdout, "collisions") == 0
    assert summary_number(robot.stdout, "distance driven") > 2500  # mm
    assert re.search(r"scan: \d+ messages, 0 malformed", bridge.stdout), bridge.stdout
    assert int(re.search(r"commands sent: (\d+)", bridge.stdout).group(1)) > 300
    odom = [
        STORE.deserialize_cdr(cdr, "nav_msgs/msg/Odometry") for *_, cdr in hub.received(odom_key)
    ]
    assert odom and hub.dropped == 0  # the robot's samples carry the attachment too
    xy = np.array([(o.pose.pose.position.x, o.pose.pose.position.y) for o in odom])
    assert np.isfinite(xy).all()
    path = np.hypot(*np.diff(xy, axis=0).T).sum()  # metres, as the robot reports them
    assert path == pytest.approx(summary_number(robot.stdout, "distance driven") / 1000, abs=0.5)
    assert "Traceback" not in robot.stderr + bridge.stderr


def test_the_repl_drives_a_robot_on_rmw_zenoh(grl, hub, repl):
    robot = grl("robot", "--middleware", "rmw_zenoh", "--connect", hub.endpoint)
    robot.wait_for("robot:")
    cmd_key = f"0/cmd_vel/{TWIST_DDS}/{TWIST_HASH}"
    hub.subscribe_strict(cmd_key)
    child = repl(
        "--robot", "turtlebot", "--middleware", "rmw_zenoh", "--connect", hub.endpoint, prompt=False
    )
    child.expect("running without the robot until the program defines base")
    child.expect("grl>")
    child.send("(define-input sonar (make-vector 16 3000.0))\r")
    child.send(
        "(define-output base (rt-vector 0.0 (if (< (vector-ref sonar 0) 600.0) 0.0 150.0)))\r"
    )
    child.expect(r"the robot \(turtlebot\) is driven now: sonar <- scan")
    child.expect("grl>")  # the definition's evaluation is over: Ctrl-D meets an empty prompt
    eventually(lambda: any(t.linear.x == pytest.approx(0.15) for t in twists(hub, cmd_key)))
    child.sendeof()
    child.expect(pexpect.EOF)
    assert is_zero(twists(hub, cmd_key)[-1]) and hub.dropped == 0
    assert robot.finish(interrupt=True) == 0
    assert re.search(r"cmd_vel: \d+ commands, 0 malformed", robot.stdout), robot.stdout
