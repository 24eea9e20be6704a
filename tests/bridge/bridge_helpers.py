"""Helpers of the bridge tests: free loopback ports, `grl` subprocesses that are always
cleaned up, and a test peer written directly with zenoh and rosbags (not through
grl's own encoder), so the tests check grl against the wire format itself.

Every session here is on 127.0.0.1 with multicast scouting off.
"""

from __future__ import annotations

import json
import math
import os
import queue
import signal
import socket
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import zenoh  # the test extra installs the ros extra: these tests must run, not skip
from rosbags import typesys as rosbags_typesys

ROOT = Path(__file__).resolve().parents[2]
TURTLEBOT = ROOT / "grl" / "bridge" / "profiles" / "turtlebot.toml"
STORE = rosbags_typesys.get_typestore(rosbags_typesys.Stores.ROS2_HUMBLE)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def endpoint() -> str:
    return f"tcp/127.0.0.1:{free_port()}"


class Grl:
    """A `grl` command running in a subprocess, its output collected as it comes."""

    def __init__(self, *args: str, cwd: Path = ROOT) -> None:
        self.args = args
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "grl", *args],
            cwd=cwd,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env={**os.environ, "PYTHONFAULTHANDLER": "1"},  # SIGABRT prints every thread
        )
        self.out: list[str] = []
        self.err: list[str] = []
        self._lines: queue.Queue[str] = queue.Queue()
        self._errors: queue.Queue[str] = queue.Queue()
        self._readers = [
            threading.Thread(target=self._read, args=(stream, into), daemon=True)
            for stream, into in ((self.proc.stdout, self.out), (self.proc.stderr, self.err))
        ]
        for t in self._readers:
            t.start()

    def _read(self, stream, into: list[str]) -> None:
        for line in stream:
            into.append(line)
            (self._lines if into is self.out else self._errors).put(line)

    def wait_for(self, text: str, timeout: float = 20.0, stderr: bool = False) -> str:
        """The first line of standard output (or error) from now on holding `text`
        (fails after `timeout`)."""
        lines = self._errors if stderr else self._lines
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            try:
                line = lines.get(timeout=0.1)
            except queue.Empty:
                if self.proc.poll() is not None and lines.empty():
                    break
                continue
            if text in line:
                return line
        raise AssertionError(
            f"grl {' '.join(self.args)} never printed {text!r}; "
            f"stdout {''.join(self.out)!r} stderr {''.join(self.err)!r}"
        )

    def finish(self, timeout: float = 30.0, interrupt: bool = False) -> int:
        """Wait for the process to end (after a Ctrl-C if `interrupt`); its status."""
        if interrupt and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
        try:
            rc = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.dump_stacks()
            raise AssertionError(
                f"grl {' '.join(self.args)} did not end in {timeout} s; "
                f"stdout {''.join(self.out)!r} stderr {''.join(self.err)!r}"
            ) from None
        for t in self._readers:  # the last lines
            t.join(timeout=5)
        return rc

    def dump_stacks(self) -> None:
        """End a hung process with SIGABRT: faulthandler (PYTHONFAULTHANDLER) writes every
        thread's stack to its stderr, which the failure then shows."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGABRT)
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass
        self.kill()
        for t in self._readers:
            t.join(timeout=5)

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(timeout=10)

    @property
    def stdout(self) -> str:
        return "".join(self.out)

    @property
    def stderr(self) -> str:
        return "".join(self.err)


def open_peer(listen: str | None = None, connect: str | None = None):
    config = zenoh.Config()
    config.insert_json5("mode", '"client"' if connect and not listen else '"peer"')
    config.insert_json5("listen/endpoints", json.dumps([listen] if listen else []))
    config.insert_json5("connect/endpoints", json.dumps([connect] if connect else []))
    config.insert_json5("scouting/multicast/enabled", "false")
    return zenoh.open(config)


class Peer:
    """A ROS 2 side made of zenoh + rosbags: publishes messages, records what arrives."""

    def __init__(self, session) -> None:
        self.session = session
        self.received: dict[str, list[tuple[float, bytes]]] = {}
        self.senders: dict[str, list[bytes]] = {}  # key -> each sample's attachment
        self._lock = threading.Lock()
        self._subs = []

    def record(self, key: str) -> None:
        def got(sample) -> None:
            attachment = sample.attachment
            with self._lock:
                self.received.setdefault(str(sample.key_expr), []).append(
                    (time.monotonic(), bytes(sample.payload.to_bytes()))
                )
                self.senders.setdefault(str(sample.key_expr), []).append(
                    b"" if attachment is None else bytes(attachment.to_bytes())
                )

        self._subs.append(self.session.declare_subscriber(key, got))

    def messages(self, key: str, msgtype: str) -> list:
        with self._lock:
            return [STORE.deserialize_cdr(b, msgtype) for _, b in self.received.get(key, [])]

    def messages_from(self, key: str, msgtype: str, pid: int) -> list:
        """The messages on `key` that the grl process `pid` published (its samples name
        it: grl/bridge/presence.py)."""
        mark = f"grl pid {pid} on ".encode()
        with self._lock:
            pairs = list(zip(self.received.get(key, []), self.senders.get(key, [])))
        return [STORE.deserialize_cdr(b, msgtype) for (_, b), who in pairs if mark in who]

    def count(self, key: str) -> int:
        with self._lock:
            return len(self.received.get(key, []))

    def put(self, key: str, message: object, msgtype: str) -> None:
        self.session.put(key, bytes(STORE.serialize_cdr(message, msgtype)))

    def put_raw(self, key: str, data: bytes) -> None:
        self.session.put(key, data)

    def wait(self, key: str, msgtype: str, test, timeout: float = 15.0):
        """The first message on `key` from now on for which test(message) is true."""
        seen = self.count(key)
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            with self._lock:
                fresh = self.received.get(key, [])[seen:]
            for _, b in fresh:
                seen += 1
                m = STORE.deserialize_cdr(b, msgtype)
                if test(m):
                    return m
            time.sleep(0.02)
        raise AssertionError(f"no message on {key} passed the test in {timeout} s")

    def close(self) -> None:
        for s in self._subs:
            s.undeclare()
        self.session.close()


class Feed:
    """Publishes the latest scan and odometry (if any) every 50 ms until paused or stopped."""

    def __init__(self, peer, scan, odom=None) -> None:
        self.peer, self.scan, self.odom = peer, scan, odom
        self.running = threading.Event()
        self.done = threading.Event()
        self.idle = threading.Event()  # set once a wait for `running` found it clear
        self.last = 0.0
        self.thread = threading.Thread(target=self._main, daemon=True)
        self.thread.start()

    def _main(self) -> None:
        while not self.done.is_set():
            if self.running.wait(0.05):
                self.peer.put("scan", self.scan, "sensor_msgs/msg/LaserScan")
                if self.odom is not None:
                    self.peer.put("odom", self.odom, "nav_msgs/msg/Odometry")
                self.last = time.monotonic()
                time.sleep(0.05)
            else:
                self.idle.set()

    def pause(self, timeout: float = 5.0) -> None:
        """Stop publishing; returns once the last message is sent (`last` is its time)."""
        self.idle.clear()
        self.running.clear()
        assert self.idle.wait(timeout), "the feed did not pause"

    def stop(self) -> None:
        self.done.set()
        self.thread.join(timeout=5)


def twist(rotation: float):
    """A Twist that turns at `rotation` rad/s."""
    v3 = STORE.types["geometry_msgs/msg/Vector3"]
    return STORE.types["geometry_msgs/msg/Twist"](
        linear=v3(x=0.0, y=0.0, z=0.0), angular=v3(x=0.0, y=0.0, z=rotation)
    )


@contextmanager
def commanding(p, rotation: float):
    """A commander that is not grl: `p` publishes cmd_vel at 20 Hz inside the block."""
    done = threading.Event()

    def main() -> None:
        while not done.wait(0.05):
            p.put("cmd_vel", twist(rotation), "geometry_msgs/msg/Twist")

    thread = threading.Thread(target=main, daemon=True)
    thread.start()
    try:
        yield
    finally:
        done.set()
        thread.join(timeout=5)


# --- messages, built with rosbags' own classes -------------------------------------


def header():
    t = STORE.types["builtin_interfaces/msg/Time"](sec=0, nanosec=0)
    return STORE.types["std_msgs/msg/Header"](stamp=t, frame_id="base_scan")


def laser_scan(
    ranges,
    angle_min: float = -math.pi,
    increment: float = math.radians(1.0),
    range_min: float = 0.12,
    range_max: float = 3.5,
):
    import numpy as np

    return STORE.types["sensor_msgs/msg/LaserScan"](
        header=header(),
        angle_min=angle_min,
        angle_max=angle_min + increment * (len(ranges) - 1),
        angle_increment=increment,
        time_increment=0.0,
        scan_time=0.05,
        range_min=range_min,
        range_max=range_max,
        ranges=np.asarray(ranges, dtype=np.float32),
        intensities=np.zeros(0, dtype=np.float32),
    )


def odometry(x: float, y: float, yaw: float):
    import numpy as np

    T = STORE.types
    pose = T["geometry_msgs/msg/Pose"](
        position=T["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
        orientation=T["geometry_msgs/msg/Quaternion"](
            x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)
        ),
    )
    zero3 = T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)
    twist = T["geometry_msgs/msg/Twist"](linear=zero3, angular=zero3)
    return T["nav_msgs/msg/Odometry"](
        header=header(),
        child_frame_id="base_footprint",
        pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=np.zeros(36)),
        twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=np.zeros(36)),
    )


def float64(value: float):
    return STORE.types["std_msgs/msg/Float64"](data=value)


def is_zero(twist) -> bool:
    return all(
        v == 0.0
        for v in (
            twist.linear.x,
            twist.linear.y,
            twist.linear.z,
            twist.angular.x,
            twist.angular.y,
            twist.angular.z,
        )
    )
