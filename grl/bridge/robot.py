"""`grl robot`: the simulated robot served as a ROS 2 robot, in real time, over any of the
middlewares of grl.bridge.middleware.

It publishes what a TurtleBot does: `scan` (sensor_msgs/msg/LaserScan, 360 beams
from the centre, metres), `odom` (nav_msgs/msg/Odometry: the pose in the world's
frame in metres, the heading as a quaternion, the speeds) and `bumper`
(std_msgs/msg/Bool), and it obeys `cmd_vel` (geometry_msgs/msg/Twist). Like most
bases it stops when cmd_vel has been silent for half a second, and a command that
is not finite stops it rather than being clamped into a speed. The QoS are a TurtleBot
driver's: the scan and the bumper best effort, depth 5 (sensor data); odom and cmd_vel
reliable, depth 10 (turtlebot3_node's).
"""

from __future__ import annotations

import math
import sys
import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, cast

import numpy as np

from grl.errors import GrlError
from grl.sim import ClosestApproach, Noise, Robot, World

from . import messages
from .commanders import Commanders, and_list
from .middleware import COMMAND_QOS, SENSOR_QOS, Transport, is_transport
from .pace import Pace
from .session import ZenohBridge, ros_name, topic_key

if TYPE_CHECKING:
    import zenoh

BEAMS = 360
RANGE_MIN, RANGE_MAX = 0.12, 3.5  # metres, as a TurtleBot's LDS-01 reports
COMMAND_TIMEOUT = 0.5  # seconds without cmd_vel before the base stops
TOPICS = {  # what the robot serves: topic -> (type, QoS)
    "scan": ("sensor_msgs/msg/LaserScan", SENSOR_QOS),
    "odom": ("nav_msgs/msg/Odometry", COMMAND_QOS),
    "bumper": ("std_msgs/msg/Bool", SENSOR_QOS),
    "cmd_vel": ("geometry_msgs/msg/Twist", COMMAND_QOS),
}


class RobotServer:
    """A simulated robot in `world` on an open Transport (or a Zenoh session, served as
    zenoh-bridge-ros2dds would)."""

    def __init__(
        self,
        world: World,
        session: Transport | zenoh.Session,
        namespace: str = "",
        rate: float = 20.0,
        report: Callable[[str], None] | None = None,
        robot: Robot | None = None,  # one of a fleet's (grl.sim.fleet); else a new one
    ) -> None:
        if not rate > 0:
            raise GrlError(f"--rate must be positive, not {rate:g}")
        self.world = world
        self.robot = robot or Robot(*world.start)
        self.transport = (
            session if is_transport(session) else ZenohBridge(cast("zenoh.Session", session))
        )
        self.namespace = namespace.strip("/")
        self.rate = rate
        self.report = report or (lambda text: print(text, file=sys.stderr, flush=True))
        self.cycles = 0
        self.commands = 0
        self.malformed = 0
        self.two = False  # two commanders heard at once: the robot stops (a fault)
        self.pace = Pace()
        self._commanders: Commanders | None = None  # created at the first tick
        self.seconds = 0.0
        self._command = (0.0, 0.0, -math.inf)  # rotation rad/s, translation mm/s, when
        self._speeds = (0.0, 0.0)
        self._beams = np.arange(BEAMS) * (2 * math.pi / BEAMS)
        self._scan = messages.new_message("sensor_msgs/msg/LaserScan")
        self._scan.header.frame_id = "base_scan"
        self._scan.angle_min, self._scan.angle_increment = 0.0, 2 * math.pi / BEAMS
        self._scan.angle_max = (BEAMS - 1) * 2 * math.pi / BEAMS
        self._scan.scan_time = 1.0 / rate
        self._scan.range_min, self._scan.range_max = RANGE_MIN, RANGE_MAX
        self._odom = messages.new_message("nav_msgs/msg/Odometry")
        self._odom.header.frame_id, self._odom.child_frame_id = "odom", "base_footprint"
        self._bumper = messages.new_message("std_msgs/msg/Bool")
        self.keys = {t: topic_key(t, self.namespace) for t in ("scan", "odom", "bumper", "cmd_vel")}
        names = {t: ros_name(t, self.namespace) for t in TOPICS}
        self._pubs = {
            t: self.transport.publisher(names[t], *TOPICS[t]) for t in ("scan", "odom", "bumper")
        }
        self._sub = self.transport.subscriber(names["cmd_vel"], *TOPICS["cmd_vel"], self._receive)
        # after each publish, (its number from 0, seconds since the start): a live view
        # or recording of the robot (grl robot --foxglove/--record, grl.observe)
        self.watchers: list[Callable[[int, float], None]] = []
        self.readings: np.ndarray | None = None  # the last scan, mm from the centre
        self.published = 0
        self._start = time.monotonic()
        self.approach = ClosestApproach()  # the summary's closest approach to a wall
        self.approach.update(world, self.robot, 0.0)
        self.noise: Noise | None = None  # errors in the scan and the odometry (--noise)

    def _receive(self, data: bytes) -> None:
        """A cmd_vel (in the middleware's thread)."""
        try:
            twist = messages.decode(data, "geometry_msgs/msg/Twist")
            rotation, translation = float(twist.angular.z), float(twist.linear.x) * 1000.0
        except Exception as e:  # nothing a peer sends may stop the robot
            self._bad(e)
            return
        if not (math.isfinite(rotation) and math.isfinite(translation)):
            self._command = (0.0, 0.0, time.monotonic())  # stop; never clamp a NaN
            self._bad(GrlError(f"cmd_vel is not finite ({rotation}, {translation}): stopped"))
            return
        self._command = (rotation, translation, time.monotonic())
        self.commands += 1

    def _bad(self, e: Exception) -> None:
        self.malformed += 1
        if self.malformed == 1:
            why = e.sentence() if isinstance(e, GrlError) else f"{type(e).__name__}: {e}"
            self.report(
                f"{self.keys['cmd_vel']}: a malformed command, not used ({why}); "
                "further ones are counted"
            )

    def _commanded(self) -> bool:
        """Whether one commander at most is heard on cmd_vel (each new one reported, and
        when it goes): two at once are a fault (SPEC §10.1), in which the robot stops."""
        if self._commanders is None:
            self._commanders = Commanders(self.transport, self.report)
        names, new, gone = self._commanders.check(ros_name("cmd_vel", self.namespace))
        key, fault = self.keys["cmd_vel"], len(names) > 1
        if gone:
            self.report(
                f"{key}: {and_list(gone)} stopped commanding"
                + (f": one commander again, {names[0]}" if self.two and len(names) == 1 else "")
            )
        if new:
            if fault:
                self.report(
                    f"{key}: {'a second' if len(names) == 2 else 'another'} commander: "
                    f"{and_list(names)}: the robot stops while more than one commands"
                )
            else:
                self.report(f"{key}: commanded by {names[0]}")
        self.two = fault
        return not fault

    def tick(self, dt: float) -> None:
        """Drive for `dt` seconds on the latest command, then publish the sensors."""
        self.move(dt)
        self.publish()
        self.cycles += 1

    def move(self, dt: float) -> None:
        """Drive for `dt` seconds on the latest command (zero when it is stale or two
        commanders are heard)."""
        rotation, translation, when = self._command
        commanded = self._commanded()  # every tick, so each commander is reported
        if time.monotonic() - when > COMMAND_TIMEOUT or not commanded:
            rotation = translation = 0.0
        r = self.robot
        odometer = r.odometer
        r.drive(self.world, rotation, translation, dt)
        moved = r.odometer - odometer
        self.approach.update(self.world, r, self.elapsed())
        self._speeds = (
            math.copysign(moved / dt, translation) if dt > 0 else 0.0,
            max(-r.max_turn, min(r.max_turn, rotation)),
        )

    def elapsed(self) -> float:
        """Seconds since the serving started."""
        return time.monotonic() - self._start

    def publish(self) -> None:
        r, scan, odom = self.robot, self._scan, self._odom
        d = self.world.ray_distances(r.x, r.y, self._beams + r.heading, RANGE_MAX * 1000.0)
        d[d >= RANGE_MAX * 1000.0] = np.inf  # REP 117: nothing in range
        x, y, heading = r.x, r.y, r.heading
        if self.noise is not None:
            d = self.noise.ranges(d, 0.0, RANGE_MAX * 1000.0)
            x, y, heading, _ = self.noise.odometry(r)
        self.readings = d
        ranges = (d / 1000.0).astype(np.float32)
        scan.ranges = ranges
        messages.stamp(scan)
        pose = odom.pose.pose
        pose.position.x, pose.position.y = x / 1000.0, y / 1000.0
        pose.orientation.z, pose.orientation.w = math.sin(heading / 2), math.cos(heading / 2)
        odom.twist.twist.linear.x = self._speeds[0] / 1000.0
        odom.twist.twist.angular.z = self._speeds[1]
        odom.header.stamp = scan.header.stamp
        self._bumper.data = bool(r.bumper)
        for topic, message in (("scan", scan), ("odom", odom), ("bumper", self._bumper)):
            self._pubs[topic].put(messages.encode(message, TOPICS[topic][0]))
        for watcher in self.watchers:
            watcher(self.published, time.monotonic() - self._start)
        self.published += 1

    def run(self, seconds: float | None = None, stop: threading.Event | None = None) -> None:
        """Serve in real time at the rate until `seconds` have passed or `stop` is set."""
        serve([self], seconds, stop)

    def status_line(self) -> str:
        """How the serving goes now: `20.0 Hz, late 0.4 ms, cmd_vel (0.50 rad/s, 200 mm/s),
        commanders: NAME` (the rate and the worst lateness over the last second)."""
        now = time.monotonic()
        rotation, translation, when = self._command
        key = self.keys["cmd_vel"]
        if now - when > COMMAND_TIMEOUT:
            command = f"{key} silent: stopped"
        elif self.two:
            command = f"{key}: stopped (two commanders)"
        else:
            command = f"{key} ({rotation:.2f} rad/s, {translation:.0f} mm/s)"
        heard = self._commanders.heard if self._commanders is not None else {}
        names = heard.get(ros_name("cmd_vel", self.namespace), [])
        return (
            f"{self.pace.text(now, self._start)}, {command}, "
            f"commanders: {and_list(names) if names else 'none'}"
        )

    def close(self) -> None:
        for p in [self._sub, *self._pubs.values()]:
            try:
                p.undeclare()
            except Exception:  # closing: nothing left to tell
                pass

    def summary(self) -> list[str]:
        r = self.robot
        rate = self.cycles / self.seconds if self.seconds > 0 else 0.0
        return [
            f"served {self.cycles} cycles ({self.seconds:.2f} s) at {rate:.1f} Hz "
            f"in world {self.world.name}",
            f"distance driven: {r.odometer:.0f} mm",
            f"collisions: {r.collisions}",
            self.approach.line(),
            *([self.noise.describe()] if self.noise is not None else []),  # --noise
            f"final pose: x {r.x:.0f} mm, y {r.y:.0f} mm, heading {r.heading:.2f} rad",
            f"{self.keys['cmd_vel']}: {self.commands} commands, {self.malformed} malformed",
        ]


def serve(
    servers: list[RobotServer],
    seconds: float | None = None,
    stop: threading.Event | None = None,
    settle: Callable[[], None] | None = None,
) -> None:
    """Serve robots in real time at the first one's rate until `seconds` have passed or
    `stop` is set. Each step every robot moves on its latest command, then `settle()` (a
    fleet's: grl.sim.fleet), then each publishes its sensors."""
    period = 1.0 / servers[0].rate
    start = last = deadline = time.monotonic()
    for server in servers:
        server._start = start
        server.publish()  # the sensors are there before the first command
    while not (stop is not None and stop.is_set()):
        now = time.monotonic()
        if seconds is not None and now - start >= seconds:
            break
        deadline += period
        if deadline > now:
            if stop is not None:
                stop.wait(deadline - now)
            else:
                time.sleep(deadline - now)
        elif now - deadline > 1.0:
            deadline = now  # far behind (a stalled machine): no catching up
        now = time.monotonic()
        dt = min(now - last, 5 * period)
        for server in servers:
            server.pace.add(now, now - deadline)
            server.move(dt)
        if settle is not None:
            settle()
        for server in servers:
            server.publish()
            server.cycles += 1
        last = now
    for server in servers:
        server.seconds = time.monotonic() - start
