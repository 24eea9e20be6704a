"""Benchmark of the ROS 2 bridge: the round trip from a scan published to the cmd_vel it
causes, on loopback, and the bridge's CPU per cycle; with --fleet, how many robot/bridge
pairs run at 20 Hz with every bridge's lateness p99 under 10 ms.

Run: python bench/bridge.py [--middleware zenoh-bridge|rmw_zenoh|dds] (about 40 s), or
python bench/bridge.py --fleet [--middleware M] [--seconds 15] (a few minutes). DDS runs on
loopback only (CYCLONEDDS_URI is set to a loopback configuration unless already set).

The round trip starts `grl bridge` at 50 Hz on the turtlebot profile with a program
whose speed is the front sonar,

  (define-output base (rt-vector 0.0 (vector-ref sonar 0)))

and, in this process, a ROS 2 peer (a grl transport of the middleware, the messages
made by rosbags; on Zenoh middlewares its session is the hub the others connect to)
that publishes a LaserScan about every 20 ms (jittered, so the scans fall at every phase of the
bridge's cycle), each scan's ranges coding its number. A cmd_vel whose linear.x
decodes to scan k closes k's round trip: latency = when it arrived - when k was
published. Scans superseded before a cycle read them have no round trip. The bridge's
CPU time (user + system, from /proc) over the measured window, divided by the cycles
it ran, is its CPU per cycle. Target (DESIGN.md): p99 < one period (20 ms) + 5 ms.

The fleet (bench/bridge_fleet.py): `grl robot --robots N` and N `grl bridge --namespace
robotK` processes of a program that drives on the scan, for --seconds each, N = 1, 2, ...
until a bridge's lateness p99 (from its summary) reaches 10 ms or it runs below 19.5 Hz.
"""

from __future__ import annotations

import json
import os
import random
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

if "CYCLONEDDS_URI" not in os.environ:  # DDS on loopback only, before cyclonedds is imported
    os.environ["CYCLONEDDS_URI"] = (
        '<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface '
        'address="127.0.0.1"/></Interfaces><AllowMulticast>false</AllowMulticast></General>'
        "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>60"
        '</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers>'
        "<SPDPInterval>1s</SPDPInterval></Discovery>"
        "</Domain></CycloneDDS>"
    )
import zenoh
from rosbags.typesys import Stores, get_typestore

ROOT = Path(__file__).resolve().parent.parent
HZ = 50
ROUND_TRIPS = 1000
PROGRAM = """(define-input sonar (make-vector 16 3000.0))
(define-output base (rt-vector 0.0 (vector-ref sonar 0)))
"""
STORE = get_typestore(Stores.ROS2_HUMBLE)


def code(k: int) -> float:
    """Scan k's range in metres: sonar 0 (mm from the rim) becomes 300 + k % 2500."""
    return (300 + k % 2500 + 200) / 1000.0


def scan(k: int) -> bytes:
    T = STORE.types
    header = T["std_msgs/msg/Header"](
        stamp=T["builtin_interfaces/msg/Time"](sec=0, nanosec=0), frame_id="base_scan"
    )
    msg = T["sensor_msgs/msg/LaserScan"](
        header=header,
        angle_min=0.0,
        angle_max=2 * np.pi * 359 / 360,
        angle_increment=2 * np.pi / 360,
        time_increment=0.0,
        scan_time=1 / HZ,
        range_min=0.12,
        range_max=3.5,
        ranges=np.full(360, code(k), dtype=np.float32),
        intensities=np.zeros(0, dtype=np.float32),
    )
    return bytes(STORE.serialize_cdr(msg, "sensor_msgs/msg/LaserScan"))


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def main() -> None:
    import argparse

    parser = argparse.ArgumentParser(description="grl bridge benchmark")
    parser.add_argument("--middleware", default="zenoh-bridge", help="zenoh-bridge, rmw_zenoh, dds")
    parser.add_argument("--fleet", action="store_true", help="how many robot/bridge pairs")
    parser.add_argument("--seconds", type=float, default=15.0, help="each fleet size's run")
    parser.add_argument("--max", type=int, default=12, help="the largest fleet tried")
    parser.add_argument(
        "--late-ms", type=float, default=10.0, help="the fleet's bound on lateness p99"
    )
    args = parser.parse_args()
    if args.fleet:
        from bridge_fleet import fleet

        fleet(args.middleware, args.seconds, args.max, args.late_ms)
    else:
        round_trip(args.middleware)


def peer(middleware: str):
    """(a transport of `middleware` in this process, the bridge's options to reach it,
    what to close)."""
    from grl.bridge.middleware import open_transport

    if middleware == "dds":
        domain = random.randint(1, 232)
        t = open_transport("dds", domain=domain, distro="jazzy")
        return t, ["--middleware", "dds", "--domain", str(domain)], [t.close]
    ep = hub_endpoint()
    session = hub(ep)
    t = open_transport(middleware, session=session, node_name="bench")
    return t, ["--middleware", middleware, "--connect", ep], [t.close, session.close]


def hub_endpoint() -> str:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return f"tcp/127.0.0.1:{s.getsockname()[1]}"


def hub(ep: str) -> zenoh.Session:
    """A Zenoh peer listening on `ep`: zenoh-bridge-ros2dds's or a router's place."""
    config = zenoh.Config()
    config.insert_json5("mode", '"peer"')
    config.insert_json5("listen/endpoints", json.dumps([ep]))
    config.insert_json5("connect/endpoints", "[]")
    config.insert_json5("scouting/multicast/enabled", "false")
    return zenoh.open(config)


def round_trip(middleware: str) -> None:
    from grl.bridge.middleware import COMMAND_QOS, SENSOR_QOS

    transport, options, closers = peer(middleware)
    sent: dict[int, float] = {}
    latencies: list[float] = []
    closed: set[int] = set()
    commands = [0]
    lock = threading.Lock()

    def on_twist(data: bytes) -> None:
        now = time.monotonic()
        twist = STORE.deserialize_cdr(data, "geometry_msgs/msg/Twist")
        with lock:
            commands[0] += 1
            mm = round(twist.linear.x * 1000.0)
            if mm < 300:
                return  # a zero command (no scan yet)
            for k in (k for k in sent if 300 + k % 2500 == mm and k not in closed):
                closed.add(k)
                latencies.append(now - sent[k])
                break

    transport.subscriber("/cmd_vel", "geometry_msgs/msg/Twist", COMMAND_QOS, on_twist)
    scans = transport.publisher("/scan", "sensor_msgs/msg/LaserScan", SENSOR_QOS)
    with tempfile.TemporaryDirectory() as tmp:
        program = Path(tmp) / "speed.grl"
        program.write_text(PROGRAM)
        bridge = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "grl",
                "bridge",
                str(program),
                "--robot",
                "turtlebot",
                *options,
                "--hz",
                str(HZ),
            ],
            cwd=ROOT,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        try:
            k = 0
            while commands[0] == 0:  # the bridge is up once its first (zero) command comes
                time.sleep(0.05)
            for k in range(50):  # warm up: routes, the first messages
                scans.put(scan(k))
                time.sleep(1 / HZ)
            with lock:
                latencies.clear()
                start_commands = commands[0]
            cpu0, t0 = cpu_seconds(bridge.pid), time.monotonic()
            k = 1000
            while len(latencies) < ROUND_TRIPS:
                data = scan(k)
                with lock:
                    sent[k] = time.monotonic()
                scans.put(data)
                sent.pop(k - 2000, None)
                k += 1
                time.sleep(random.uniform(0.75, 1.25) / HZ)
            cpu1, t1 = cpu_seconds(bridge.pid), time.monotonic()
            with lock:
                cycles = commands[0] - start_commands
            bridge.send_signal(2)  # Ctrl-C: the summary
            out, _ = bridge.communicate(timeout=30)
        finally:
            if bridge.poll() is None:
                bridge.kill()
    for close in closers:
        close()
    ms = np.array(latencies) * 1000.0
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(
        f"bridge at {HZ} Hz on {middleware}, loopback, {len(ms)} round trips of "
        f"{k - 1000} scans published"
    )
    print(
        f"round trip scan -> cmd_vel: p50 {np.percentile(ms, 50):.1f} ms, "
        f"p99 {np.percentile(ms, 99):.1f} ms, max {ms.max():.1f} ms "
        f"(target p99 < {1000 / HZ + 5:.0f} ms)"
    )
    print(
        f"bridge CPU: {(cpu1 - cpu0) / cycles * 1e3:.2f} ms per cycle over {cycles} cycles "
        f"({100 * (cpu1 - cpu0) / (t1 - t0):.0f}% of one core)"
    )
    print(out.strip().splitlines()[-3] if out.strip() else "")


if __name__ == "__main__":
    main()
