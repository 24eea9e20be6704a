"""The wall follower (examples/wall-follow.grl) on the simulator in the corridor world,
at 100 Hz of wall time: lateness and per-cycle memory.

Run: python bench/wall.py [--cycles N] (bench/step.py runs it too). Each cycle is one
`Simulation.step()` (sonar into the program, one cycle, the base command drives the
robot), scheduled as `Runtime.run(hz=...)` does: each deadline the previous one plus
the period, the loop sleeping until it. Lateness is how long after its deadline a
cycle started (p50, p99, max). Memory: tracemalloc's bytes allocated during one cycle
(the peak above the level before it, median over the cycles), what stays allocated
per cycle after all of them (the growth over the run divided by the cycles), and the
same peak and the time of the program's own cycle (`rt.step()` alone).
"""

from __future__ import annotations

import argparse
import statistics
import time
import tracemalloc
from pathlib import Path

from grl import Runtime
from grl.sim.simulation import Simulation
from grl.sim.world import load_world

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "wall-follow.grl"


def simulation() -> Simulation:
    rt = Runtime(dt=0.01)
    rt.load(str(EXAMPLE))
    return Simulation(rt, load_world("corridor"))


def lateness(cycles: int, hz: float = 100.0) -> dict:
    sim = simulation()
    period = 1.0 / hz
    late = []
    compute = []
    start = time.perf_counter()
    for k in range(cycles):
        deadline = start + k * period
        now = time.perf_counter()
        if now < deadline:
            time.sleep(deadline - now)
            now = time.perf_counter()
        late.append(max(0.0, now - deadline))
        sim.step()
        compute.append(time.perf_counter() - now)
    late.sort()
    return {
        "rate": cycles / (time.perf_counter() - start),
        "p50": late[len(late) // 2],
        "p99": late[int(0.99 * (len(late) - 1))],
        "max": late[-1],
        "cycle": statistics.median(compute),
    }


def memory(cycles: int) -> dict:
    sim = simulation()
    for _ in range(50):  # warm: caches, the path list's first growth
        sim.step()
    tracemalloc.start()
    peaks = []
    base = tracemalloc.get_traced_memory()[0]
    for _ in range(cycles):
        tracemalloc.reset_peak()
        before = tracemalloc.get_traced_memory()[0]
        sim.step()
        peaks.append(tracemalloc.get_traced_memory()[1] - before)
    kept = tracemalloc.get_traced_memory()[0] - base
    program = []  # the program's own cycle, the robot standing still
    for _ in range(cycles):
        tracemalloc.reset_peak()
        before = tracemalloc.get_traced_memory()[0]
        sim.rt.step()
        program.append(tracemalloc.get_traced_memory()[1] - before)
    tracemalloc.stop()
    return {
        "per_cycle": statistics.median(peaks),
        "kept": kept / cycles,
        "program": statistics.median(program),
    }


def program_time(cycles: int = 300, repeat: int = 7) -> float:
    """µs of the program's own cycle (rt.step with the last readings), median of rounds."""
    sim = simulation()
    for _ in range(50):
        sim.step()
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(cycles):
            sim.rt.step()
        times.append((time.perf_counter() - t) / cycles)
    return statistics.median(times) * 1e6


def main(cycles: int = 1000) -> None:
    r = lateness(cycles)
    m = memory(min(cycles, 500))
    print(
        f"wall follower on the simulator, {cycles} cycles at 100 Hz: {r['rate']:.1f} Hz, "
        f"lateness p50 {r['p50'] * 1e3:.3f} ms, p99 {r['p99'] * 1e3:.3f} ms, "
        f"max {r['max'] * 1e3:.3f} ms; a cycle (sim.step) {r['cycle'] * 1e6:.0f} us"
    )
    print(
        f"  memory: {m['per_cycle'] / 1024:.1f} KiB allocated within a cycle (median), "
        f"{m['kept']:.0f} bytes per cycle kept; the program's own cycle (rt.step) "
        f"{m['program'] / 1024:.1f} KiB and {program_time():.1f} us"
    )


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cycles", type=int, default=1000)
    main(parser.parse_args().cycles)
