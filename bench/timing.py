"""Interleaved timing, the one way the benchmarks time what they compare."""

from __future__ import annotations

import gc
import statistics
import time

CYCLES = 300  # per timed run
REPEAT = 7  # interleaved rounds; the median is reported


def interleaved(runs: dict, repeat: int = REPEAT, cycles: int = CYCLES) -> dict[str, float]:
    """Microseconds per cycle of each of `runs` (name -> run(n) doing n cycles): the
    median of `repeat` rounds, each round running every one once, in turn, so a change
    of the machine's load reaches all of them alike."""
    times: dict[str, list[float]] = {name: [] for name in runs}
    for _ in range(repeat):
        for name, run in runs.items():
            gc.collect()
            t = time.perf_counter()
            run(cycles)
            times[name].append(time.perf_counter() - t)
    return {name: statistics.median(v) / cycles * 1e6 for name, v in times.items()}
