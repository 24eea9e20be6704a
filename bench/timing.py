"""Interleaved timing, the one way the benchmarks time what they compare."""

from __future__ import annotations

import gc
import statistics
import time

CYCLES = 300  # per timed run
REPEAT = 7  # interleaved rounds; the median is reported


def interleaved(
    runs: dict, repeat: int = REPEAT, cycles: int = CYCLES, clock=time.perf_counter
) -> dict[str, float]:
    """Microseconds per cycle of each of `runs` (name -> run(n) doing n cycles): the
    median of `repeat` rounds, each round running every one once, in turn, so a change
    of the machine's load reaches all of them alike. `clock`: wall time by default;
    time.process_time for the CPU time the process got (an absolute figure on a machine
    that others load)."""
    times: dict[str, list[float]] = {name: [] for name in runs}
    for _ in range(repeat):
        for name, run in runs.items():
            gc.collect()
            t = clock()
            run(cycles)
            times[name].append(clock() - t)
    return {name: statistics.median(v) / cycles * 1e6 for name, v in times.items()}
