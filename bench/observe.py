"""Benchmark of MCAP recording: a simulated run with `--record FILE.mcap`'s work, against
the same run without it.

Run: python bench/observe.py (about a minute). For each example (patrol in the arena,
wall-follow in the corridor, wander in the cluttered room) it times, interleaved in
this process, blocks of CYCLES cycles of

  (a) the simulator alone: `Simulation.step()` per cycle, as `grl sim` runs it;
  (b) the same, plus `Observer.publish()` into an MCAP file after each cycle, with the
      simulator's channels (pose, sonar, path): what `grl sim --record run.mcap` does.

Each block starts from a fresh runtime and robot, so both do the same cycles. The
medians of REPEAT blocks are compared. Target (DESIGN.md): b/a <= 1.25.
"""

from __future__ import annotations

import os
import statistics
import tempfile
import time
from pathlib import Path

from grl import Runtime
from grl.observe import Observer, watch_simulation
from grl.sim import Simulation, load_world

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
RUNS = [("patrol.grl", "arena"), ("wall-follow.grl", "corridor"), ("wander.grl", "cluttered")]
CYCLES = 1000
REPEAT = 9


def block(program: str, world: str, record: str | None) -> float:
    rt = Runtime(dt=0.05)
    rt.load(str(EXAMPLES / program))
    sim = Simulation(rt, load_world(world))
    obs = None
    if record:
        obs = Observer(rt, record=record, program=str(EXAMPLES / program))
        watch_simulation(obs, sim)
    start = time.perf_counter()
    for _ in range(CYCLES):
        sim.step()
        if obs is not None:
            obs.publish()
    if obs is not None:
        obs.close()  # finishing the file is part of recording
    return time.perf_counter() - start


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "run.mcap")
        print(f"{'run':<28} {'alone':>10} {'recording':>10} {'ratio':>6}")
        for program, world in RUNS:
            alone, recording = [], []
            block(program, world, None)  # warm up: imports, first link
            block(program, world, path)
            for _ in range(REPEAT):
                alone.append(block(program, world, None))
                recording.append(block(program, world, path))
            a, b = statistics.median(alone), statistics.median(recording)
            size = os.path.getsize(path)
            print(f"{program + ' in ' + world:<28} {a / CYCLES * 1e6:8.1f}us "
                  f"{b / CYCLES * 1e6:8.1f}us {b / a:6.2f}   ({size / CYCLES:.0f} bytes/cycle)")


if __name__ == "__main__":
    main()
