"""Benchmark of MCAP recording: a simulated run with `--record FILE.mcap`'s work, against
the same run without it.

Run: python bench/observe.py [recording] [server] [viewer] (about three minutes for
all; name the rows to time only those), or python bench/observe.py publish: the
median `Observer.publish()` call of a recorded run, in place in the loop (with and
without a server), and what the calls that send a batch to the writer cost per cycle.

For each example (patrol in the arena, wall-follow in the corridor, wander in the
cluttered room) it times, interleaved in this process, blocks of CYCLES cycles (a
two-minute run at dt 0.05, the issue's example) of

  (a) the simulator alone: `Simulation.step()` per cycle, as `grl sim` runs it;
  (b) the same, plus `Observer.publish()` into an MCAP file after each cycle, with the
      simulator's channels (pose, sonar, path): what `grl sim --record run.mcap` does.
      The block ends when the file is finished (`Observer.close()`).
  (c) (b) with a Foxglove server on 127.0.0.1 (an ephemeral port) beside the file, no
      viewer connected: `grl sim --record run.mcap --foxglove 127.0.0.1:0`;
  (d) (c) with one viewer, a client process on the same machine subscribed to every
      channel: each message it takes is encoded once, in the loop, and the file gets it
      as it is (the writer makes only the rest). Its first cycle is run before the clock
      starts (the value channels open there, and the viewer subscribes to them), so (d)
      times CYCLES - 1 cycles and its figures are per cycle.

Each block starts from a fresh runtime and robot, so all do the same cycles. The
medians of REPEAT blocks are compared: wall time (what a user waits; the writer
process runs beside the loop, so this needs a free core), the CPU time of the loop's
process, and the writer's CPU time per cycle as it counts it from its start (its
start-up, measured with empty recordings, is given apart, with the time `Observer(...)`
takes to start the writer). "cpu total" is (loop + writer) / alone: what the wall ratio tends
to on a machine with no free core. Target (DESIGN.md): b/a <= 1.25 in wall time.
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from grl import Runtime
from grl.observe import Observer, sinks, watch_simulation
from grl.sim import Simulation, load_world

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
RUNS = [("patrol.grl", "arena"), ("wall-follow.grl", "corridor"), ("wander.grl", "cluttered")]
CYCLES = 2400
REPEAT = 9


def _children() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


# A viewer: a process that, for each URL it reads on standard input, subscribes to every
# channel the server there advertises and reads until the server stops.
VIEWER = """
import json, sys
from websockets.sync.client import connect
from websockets import ConnectionClosed
for url in sys.stdin:
    with connect(url.strip(), subprotocols=["foxglove.sdk.v1"], open_timeout=30) as ws:
        n = 0
        try:
            while True:
                frame = ws.recv(timeout=120)
                if isinstance(frame, str):
                    msg = json.loads(frame)
                    if msg["op"] == "advertise":
                        subs = [{"id": n + k, "channelId": c["id"]}
                                for k, c in enumerate(msg["channels"], 1)]
                        n += len(subs)
                        ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
        except ConnectionClosed:
            pass
"""


class Viewer:
    """The viewer process of (d), started once for all its blocks."""

    def __init__(self) -> None:
        self.process = subprocess.Popen(
            [sys.executable, "-c", VIEWER], stdin=subprocess.PIPE, text=True
        )

    def watch(self, url: str) -> None:
        assert self.process.stdin is not None
        self.process.stdin.write(url + "\n")
        self.process.stdin.flush()

    def close(self) -> None:
        assert self.process.stdin is not None
        self.process.stdin.close()
        self.process.wait(timeout=60)


def block(
    program: str,
    world: str,
    record: str | None,
    cycles: int = CYCLES,
    serve: bool = False,
    viewer: Viewer | None = None,
) -> tuple:
    """Wall seconds, this process's CPU seconds, the writer's CPU seconds from its start
    (as it counts them), the seconds the Observer took to start, the writer's whole CPU
    seconds (its start-up included), the cycles timed."""
    rt = Runtime(dt=0.05)
    rt.load(str(EXAMPLES / program))
    sim = Simulation(rt, load_world(world))
    obs = None
    children = _children()
    opened = time.perf_counter()
    if record:
        address = ("127.0.0.1", 0) if serve else None
        obs = Observer(rt, record=record, serve=address, program=str(EXAMPLES / program))
        watch_simulation(obs, sim)
    if viewer is not None and obs is not None and obs.server is not None:
        sim.step()
        obs.publish()  # the value channels open here: the viewer subscribes to them too
        cycles -= 1
        viewer.watch(obs.server.url)
        obs.wait_for_viewer()
    cpu = time.process_time()
    start = time.perf_counter()
    for _ in range(cycles):
        sim.step()
        if obs is not None:
            obs.publish()
    file = obs.file if obs is not None else None
    if obs is not None:
        obs.close()  # finishing the file is part of recording
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    writer = file.writer_cpu if file is not None else 0.0  # the writer's own count
    return wall, cpu, writer, start - opened, _children() - children, cycles


def per_cycle(blocks: list[tuple]) -> list[float]:
    """The medians of wall, loop CPU and writer CPU seconds per cycle timed."""
    return [statistics.median(b[i] / b[5] for b in blocks) for i in range(3)]


MODES = {  # the rows of each example after the first: (serve, with a viewer)
    "recording": (False, False),
    "+ server": (True, False),
    "+ viewer": (True, True),
}


def publish_calls(program: str, world: str, serve: bool, path: str) -> tuple[float, float]:
    """One recorded block, each `publish()` timed: the median call, and the seconds per
    cycle of the calls over 20 times it (those that send a batch to the writer: the
    pickling, the pipe, and whatever preempts the loop there)."""
    rt = Runtime(dt=0.05)
    rt.load(str(EXAMPLES / program))
    sim = Simulation(rt, load_world(world))
    address = ("127.0.0.1", 0) if serve else None
    obs = Observer(rt, record=path, serve=address, program=str(EXAMPLES / program))
    watch_simulation(obs, sim)
    calls = []
    clock = time.perf_counter
    for _ in range(CYCLES):
        sim.step()
        start = clock()
        obs.publish()
        calls.append(clock() - start)
    obs.close()
    calls = calls[10:]  # the first cycles open the channels
    median = statistics.median(calls)
    return median, sum(c for c in calls if c > 20 * median) / len(calls)


def publish(path: str) -> None:
    """`python bench/observe.py publish`: where the loop's time goes, call by call."""
    print(
        f"{'run':<28} {'':<10} {'publish()':>10} {'sending':>9}   (load {os.getloadavg()[0]:.1f})"
    )
    for program, world in RUNS:
        for k, (mode, serve) in enumerate([("recording", False), ("+ server", True)]):
            got = [publish_calls(program, world, serve, path) for _ in range(5)]
            median, sending = (statistics.median(x) for x in zip(*got))
            name = program + " in " + world if k == 0 else ""
            print(f"{name:<28} {mode:<10} {median * 1e6:8.2f}us {sending * 1e6:7.2f}us")


def main() -> None:
    sinks.DRAIN = 0  # a server's close waits for no viewer: the block times the work
    if sys.argv[1:] == ["publish"]:
        with tempfile.TemporaryDirectory() as tmp:
            publish(os.path.join(tmp, "run.mcap"))
        return
    only = sys.argv[1:]  # the modes to time besides the run alone (default: all)
    modes = {m: v for m, v in MODES.items() if not only or m.strip("+ ") in only}
    viewer = Viewer() if any(v for _, v in modes.values()) else None
    try:
        with tempfile.TemporaryDirectory() as tmp:
            run(os.path.join(tmp, "run.mcap"), modes, viewer)
    finally:
        if viewer is not None:
            viewer.close()


def run(path: str, modes: dict[str, tuple[bool, bool]], viewer: Viewer | None) -> None:
    print(
        f"{'run':<28} {'':<10} {'alone':>9} {'with it':>9} {'wall':>5} {'loop cpu':>9} "
        f"{'writer':>9} {'cpu total':>9}   (load {os.getloadavg()[0]:.1f})"
    )
    starts, opens = [], []
    for program, world in RUNS:
        alone: list[tuple] = []
        timed: dict[str, list[tuple]] = {m: [] for m in modes}
        block(program, world, None)  # warm up: imports, first link
        block(program, world, path)
        size = 0
        for _ in range(REPEAT):
            alone.append(block(program, world, None))
            for mode, (serve, watched) in modes.items():
                timed[mode].append(
                    block(program, world, path, serve=serve, viewer=viewer if watched else None)
                )
                if mode == "recording":
                    size = os.path.getsize(path)
            empty = block(program, world, path, cycles=0)  # the writer's start-up
            starts.append(empty[4] - empty[2])
            opens.append(empty[3])
        med = per_cycle(alone)
        for k, mode in enumerate(modes):
            rec = per_cycle(timed[mode])
            name = program + " in " + world if k == 0 else ""
            extra = f"   ({size / CYCLES:.0f} bytes/cycle)" if mode == "recording" else ""
            print(
                f"{name:<28} {mode:<10} {med[0] * 1e6:7.1f}us {rec[0] * 1e6:7.1f}us "
                f"{rec[0] / med[0]:5.2f} {rec[1] / med[1]:9.2f} {rec[2] * 1e6:7.1f}us "
                f"{(rec[1] + rec[2]) / med[1]:9.2f}{extra}"
            )
    print(
        f"writer start-up: {statistics.median(opens) * 1e3:.0f} ms to open, "
        f"{statistics.median(starts) * 1e3:.0f} ms of its CPU; "
        f"load {os.getloadavg()[0]:.1f} at the end"
    )


if __name__ == "__main__":
    main()
