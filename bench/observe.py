"""Benchmark of MCAP recording: a simulated run with `--record FILE.mcap`'s work, against
the same run without it.

Run: python bench/observe.py (about a minute). For each example (patrol in the arena,
wall-follow in the corridor, wander in the cluttered room) it times, interleaved in
this process, blocks of CYCLES cycles (a two-minute run at dt 0.05, the issue's
example) of

  (a) the simulator alone: `Simulation.step()` per cycle, as `grl sim` runs it;
  (b) the same, plus `Observer.publish()` into an MCAP file after each cycle, with the
      simulator's channels (pose, sonar, path): what `grl sim --record run.mcap` does.
      The block ends when the file is finished (`Observer.close()`).

Each block starts from a fresh runtime and robot, so both do the same cycles. The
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
import tempfile
import time
from pathlib import Path

from grl import Runtime
from grl.observe import Observer, watch_simulation
from grl.sim import Simulation, load_world

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
RUNS = [("patrol.grl", "arena"), ("wall-follow.grl", "corridor"), ("wander.grl", "cluttered")]
CYCLES = 2400
REPEAT = 9


def _children() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def block(program: str, world: str, record: str | None, cycles: int = CYCLES) -> tuple:
    """Wall seconds, this process's CPU seconds, the writer's CPU seconds from its start
    (as it counts them), the seconds the Observer took to start, the writer's whole CPU
    seconds (its start-up included)."""
    rt = Runtime(dt=0.05)
    rt.load(str(EXAMPLES / program))
    sim = Simulation(rt, load_world(world))
    obs = None
    children = _children()
    opened = time.perf_counter()
    if record:
        obs = Observer(rt, record=record, program=str(EXAMPLES / program))
        watch_simulation(obs, sim)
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
    return wall, cpu, writer, start - opened, _children() - children


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "run.mcap")
        print(
            f"{'run':<28} {'alone':>9} {'recording':>10} {'wall':>5} {'loop cpu':>9} "
            f"{'writer':>9} {'cpu total':>9}   (load {os.getloadavg()[0]:.1f})"
        )
        starts, opens = [], []
        for program, world in RUNS:
            alone, recording = [], []
            block(program, world, None)  # warm up: imports, first link
            block(program, world, path)
            for _ in range(REPEAT):
                alone.append(block(program, world, None))
                recording.append(block(program, world, path))
                size = os.path.getsize(path)
                empty = block(program, world, path, cycles=0)  # the writer's start-up
                starts.append(empty[4] - empty[2])
                opens.append(empty[3])
            med = [statistics.median(x) for x in zip(*alone)]
            rec = [statistics.median(x) for x in zip(*recording)]
            writer = rec[2]
            print(
                f"{program + ' in ' + world:<28} {med[0] / CYCLES * 1e6:7.1f}us "
                f"{rec[0] / CYCLES * 1e6:8.1f}us {rec[0] / med[0]:5.2f} "
                f"{rec[1] / med[1]:9.2f} {writer / CYCLES * 1e6:7.1f}us "
                f"{(rec[1] + writer) / med[1]:9.2f}   ({size / CYCLES:.0f} bytes/cycle)"
            )
        print(
            f"writer start-up: {statistics.median(opens) * 1e3:.0f} ms to open, "
            f"{statistics.median(starts) * 1e3:.0f} ms of its CPU; "
            f"load {os.getloadavg()[0]:.1f} at the end"
        )


if __name__ == "__main__":
    main()
