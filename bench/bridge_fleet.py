"""The fleet figure of bench/bridge.py (--fleet): how many robot/bridge pairs run at 20 Hz
on this machine with every bridge's cycle lateness p99 under 10 ms, on one middleware.

For N = 1, 2, ...: `grl robot --robots N` in a world of its own (8 x 8 m, a grid of start
poses 1.5 m apart) and N `grl bridge --namespace robotK` processes of a program that drives
on its scan, each for the same seconds. A size passes when every bridge's summary says
lateness p99 < 10 ms (--late-ms) and at least 19.5 Hz, and each robot served at 19.5 Hz or more. The
sizes go up until two in a row fail (one failure may be a moment of someone else's load);
the figure is the largest N that passed. The load average is printed beside each size:
the machine may be shared.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PROGRAM = """(define-input sonar (make-vector 16 3000.0))
(define-signal front (vector-min (vector-region-circular sonar 14 5)))
(define-output base
  (motor-vector (behavior #t (if (> front 500) (rt-vector 0.3 150.0) (rt-vector 1.0 0.0)))))
"""
LATE_MS, RATE = 10.0, 19.5


def world(path: Path) -> None:
    starts = [[750 + 1500 * i, 750 + 1500 * j, 0.0] for j in range(5) for i in range(5)]
    path.write_text(json.dumps({"name": "fleet", "size": [7500, 7500], "start": starts}))


def grl(*args: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "grl", *args],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def run(n: int, middleware: str, seconds: float, tmp: Path) -> tuple[list, list]:
    """N pairs for `seconds`: ([(bridge p99 ms, Hz)], [robot Hz])."""
    from bridge import hub, hub_endpoint

    closers = []
    if middleware == "dds":
        import random

        d = str(random.randint(1, 232))
        robot_ros = bridge_ros = ["--middleware", "dds", "--domain", d]
    elif middleware == "rmw_zenoh":  # the hub stands in for the router
        ep = hub_endpoint()
        closers.append(hub(ep).close)
        robot_ros = bridge_ros = ["--middleware", "rmw_zenoh", "--connect", ep]
    else:
        ep = hub_endpoint()
        robot_ros, bridge_ros = ["--listen", ep], ["--connect", ep]
    robot = grl("robot", "--robots", str(n), "--world", str(tmp / "fleet.json"), *robot_ros,
                "--status", "0")  # fmt: skip
    bridges = []
    try:
        line = robot.stdout.readline()
        if not line.startswith("robot:"):
            raise SystemExit(f"grl robot did not start: {line}{robot.stderr.read()}")
        bridges = [
            grl(
                "bridge",
                str(tmp / "drive.grl"),
                *bridge_ros,
                "--namespace",
                f"robot{k}",
                "--seconds",
                str(seconds),
                "--status",
                "0",
            )  # fmt: skip
            for k in range(1, n + 1)
        ]
        outs = [b.communicate(timeout=seconds + 120)[0] for b in bridges]
        robot.send_signal(2)
        out = robot.communicate(timeout=60)[0]
    finally:
        for p in [robot, *bridges]:
            if p.poll() is None:
                p.kill()
                p.wait(timeout=10)
        for close in closers:
            close()
    figures = []
    for text in outs:
        m = re.search(r"at ([\d.]+) Hz \(asked 20\), lateness p99 ([\d.]+) ms", text)
        figures.append((float(m.group(2)), float(m.group(1))) if m else (float("inf"), 0.0))
    rates = [float(r) for r in re.findall(r"served \d+ cycles \([\d.]+ s\) at ([\d.]+) Hz", out)]
    return figures, rates


def fleet(middleware: str, seconds: float, largest: int, late_ms: float = LATE_MS) -> None:
    with tempfile.TemporaryDirectory() as name:
        tmp = Path(name)
        world(tmp / "fleet.json")
        (tmp / "drive.grl").write_text(PROGRAM)
        passed, failed = 0, 0
        for n in range(1, largest + 1):
            load = os.getloadavg()[0]
            started = time.monotonic()
            figures, rates = run(n, middleware, seconds, tmp)
            worst = max(p for p, _ in figures)
            slowest = min([hz for _, hz in figures] + rates)
            ok = worst < late_ms and slowest >= RATE and len(rates) == n
            print(
                f"{middleware}: {n} pair{'s' if n > 1 else ''}: bridges' lateness p99 worst "
                f"{worst:.1f} ms, slowest {slowest:.1f} Hz (load average {load:.1f} before, "
                f"{os.getloadavg()[0]:.1f} after, {time.monotonic() - started:.0f} s): "
                f"{'pass' if ok else 'fail'}",
                flush=True,
            )
            if ok:
                passed, failed = n, 0
            else:
                failed += 1
                if failed == 2:
                    break
        print(
            f"{middleware}: {passed} robot/bridge pairs at 20 Hz with lateness p99 < "
            f"{late_ms:g} ms on {os.cpu_count()} cores"
        )
