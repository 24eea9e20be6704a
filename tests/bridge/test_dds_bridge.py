"""`grl.bridge.Bridge` on the dds middleware against a plain cyclonedds robot side: values
and units as the turtlebot profile says, the zero command at the end, and another ROS 2
node's cmd_vel writer refused by its node's name."""

from __future__ import annotations

import math
import threading

import pytest

pytest.importorskip("cyclonedds")  # the ros extra; the test extra installs it

from dds_peers import (
    Header,
    LaserScan,
    Time,
    Twist,
    discovery_types,
    ros_qos,
    wait_for,
)

from grl import GrlError, Runtime
from grl.bridge import Bridge

pytestmark = pytest.mark.slow  # DDS participants, a lidar thread

# turns at 0.5 rad/s and drives at the front sonar's reading (mm/s), so the command shows
# what the profile made of the scan
PROGRAM = """
(define-input sonar (make-vector 16 3000.0))
(define-output base (rt-vector 0.5 (vector-ref sonar 0)))
"""


def scan(metres: float) -> LaserScan:
    step = 2 * math.pi / 360
    return LaserScan(
        Header(Time(0, 0), "base_scan"), 0.0, 359 * step, step, 0.0, 0.05, 0.12, 3.5,
        [metres] * 360, [],
    )  # fmt: skip


class Lidar:
    """A best-effort LaserScan publisher at 20 Hz, as a lidar driver is, until stopped."""

    def __init__(self, peer, topic: str, metres: float) -> None:
        self.writer = peer.writer(topic, LaserScan, ros_qos(reliable=False, depth=5))
        self.metres = metres
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self) -> None:
        while not self.stop.wait(0.05):
            self.writer.write(scan(self.metres))

    def close(self) -> None:
        self.stop.set()
        self.thread.join(timeout=5)


@pytest.fixture
def lidar(dds_peer):
    made = []

    def make(topic: str = "rt/scan", metres: float = 1.2) -> Lidar:
        made.append(Lidar(dds_peer(), topic, metres))
        return made[-1]

    yield make
    for lidar in made:
        lidar.close()


def test_the_bridge_drives_in_the_profile_s_units_and_leaves_a_zero(dds_peer, lidar, domain):
    lidar("rt/robot1/scan", metres=1.2)
    base = dds_peer().reader("rt/robot1/cmd_vel", Twist, ros_qos(depth=100))
    rt = Runtime(dt=0.05)
    rt.eval(PROGRAM)
    got: list[Twist] = []
    bridge = Bridge(rt, "turtlebot", [], namespace="robot1", middleware="dds", domain=domain)
    try:

        def commanded() -> bool:
            bridge.step()
            got.extend(base.take(N=100))
            return any(t.linear.x != 0.0 for t in got)

        assert wait_for(commanded, seconds=15, every=0.05)
    finally:
        bridge.close()
    moving = [t for t in got if t.linear.x != 0.0][-1]
    # 1.2 m from the centre is 1000 mm from the rim (offset -200): 1000 mm/s is 1.0 m/s
    assert moving.linear.x == pytest.approx(1.0)
    assert moving.angular.z == pytest.approx(0.5)
    last = wait_for(lambda: got.extend(base.take(N=100)) or got[-1].linear.x == 0.0, seconds=5)
    assert last, "the bridge's last command was not the zero command"
    assert (got[-1].linear.x, got[-1].angular.z) == (0.0, 0.0)


def test_another_nodes_cmd_vel_writer_is_refused_by_its_name(dds_peer, domain):
    p = dds_peer()
    teleop = p.writer("rt/cmd_vel", Twist)
    gid, node, info = discovery_types(16)
    ros = p.writer("ros_discovery_info", info, ros_qos(depth=1, transient_local=True))
    ros.write(
        info(
            gid(list(p.participant.guid.bytes)),
            [node("/", "teleop_twist_keyboard", [], [gid(list(teleop.guid.bytes))])],
        )
    )
    base = p.reader("rt/cmd_vel", Twist, ros_qos(depth=100))
    rt = Runtime(dt=0.05)
    rt.eval(PROGRAM)
    with pytest.raises(GrlError) as e:
        Bridge(rt, "turtlebot", [], middleware="dds", domain=domain)
    assert e.value.message == (
        "cmd_vel: another commander already drives the robot: /teleop_twist_keyboard; "
        "stop it, or start this bridge with --shared"
    )
    assert base.take(N=100) == []  # a refused bridge sends nothing, not even a zero


def test_a_dds_transport_whose_thread_fails_stops_the_bridge_with_a_zero(dds_peer, domain):
    base = dds_peer().reader("rt/cmd_vel", Twist, ros_qos(depth=100))
    rt = Runtime(dt=0.05)
    rt.eval("(define-output base (rt-vector 0.5 100.0))")  # no input to go stale
    reports: list[str] = []
    bridge = Bridge(rt, "turtlebot", [], middleware="dds", domain=domain, report=reports.append)
    got: list[Twist] = []
    try:

        def commanded() -> bool:
            bridge.step()
            got.extend(base.take(N=100))
            return any(t.linear.x != 0.0 for t in got)

        assert wait_for(commanded, seconds=15, every=0.05)

        def fail() -> None:
            raise RuntimeError("discovery failed")

        bridge.transport._learn = fail  # a fault in the transport's own thread
        bridge.transport._waitset.set_trigger(True)  # which wakes it
        assert wait_for(lambda: any("stopped receiving" in r for r in reports), seconds=5)
        assert reports[-1] == (
            "the DDS transport stopped receiving (RuntimeError: discovery failed): "
            "no message and no other commander is heard any more"
        )
        with pytest.raises(GrlError, match=r"stopped receiving \(RuntimeError: discovery"):
            bridge.step()  # blind to other commanders: the bridge stops, it does not drive on
        assert wait_for(lambda: got.extend(base.take(N=100)) or got[-1].linear.x == 0.0, 5)
    finally:
        bridge.close()
    assert (got[-1].linear.x, got[-1].angular.z) == (0.0, 0.0)
