"""The fixed cost of a tick (issue 28): what a host pays per cycle beside the network.

    python bench/tick.py [--repeat R] [--ticks T]

One tick is what a host does every cycle: `rt.set_input(name, reading)`, `rt.step()`,
`rt.value("command")`, on bench/arbitration.py's program at N = 10 (ten condition ->
action pairs under a `behavior-or`), with a number (bands) or a vector of 10 (vector) as
the reading. Beside the whole tick, each part is timed alone, and the step function by
itself (`step_function.fn(...)`, the network's own work, no checks, no commit), in the
same interleaved rounds (medians, bench/timing.py); "fixed cost" is the tick less the
step function. Every run is a loop of the same shape, whose own cost ("the loop") is in
every figure. The figures are CPU time (time.process_time): on this shared machine wall
time moves with the other engineers' load; --wall times wall time. Target (issue 28):
the tick at most 2 us on this machine.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from arbitration import grl_runtime
from timing import interleaved


def runs(workload: str) -> dict:
    rt = grl_runtime(10, workload)
    name = "range" if workload == "bands" else "sensors"
    if workload == "bands":
        readings = [10.0 * k + 5.0 for k in range(10)]
    else:
        readings = [np.eye(10)[k] for k in range(10)]
    rt.set_input(name, readings[0])
    rt.step()
    set_input, step, value = rt.set_input, rt.step, rt.value

    def tick(n: int) -> None:
        for k in range(n):
            set_input(name, readings[k % 10])
            step()
            value("command")

    def set_only(n: int) -> None:
        for k in range(n):
            set_input(name, readings[k % 10])

    def step_only(n: int) -> None:
        for k in range(n):
            readings[k % 10]
            step()

    def value_only(n: int) -> None:
        for k in range(n):
            readings[k % 10]
            value("command")

    fn, inputs, state, dt = rt.step_function.fn, rt._input_vec, rt._state_vec, rt.dt

    def network(n: int) -> None:  # the step function alone: what the cycle computes
        for k in range(n):
            readings[k % 10]
            fn(inputs, state, 0.0, dt, k)

    def loop(n: int) -> None:
        for k in range(n):
            readings[k % 10]

    return {
        "tick: set_input + step + value": tick,
        "set_input": set_only,
        "step()": step_only,
        "value": value_only,
        "the step function alone": network,
        "the loop": loop,
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=15)
    p.add_argument("--ticks", type=int, default=20000)
    p.add_argument("--wall", action="store_true", help="wall time instead of CPU time")
    args = p.parse_args()
    clock = time.perf_counter if args.wall else time.process_time
    print(
        f"N = 10, {args.repeat} interleaved rounds of {args.ticks} ticks, medians, "
        f"{'wall' if args.wall else 'CPU'} time (us)"
    )
    for workload in ("bands", "vector"):
        times = interleaved(runs(workload), args.repeat, args.ticks, clock)
        print(f"{workload} ({'a number' if workload == 'bands' else 'a vector of 10'}):")
        for name, t in times.items():
            print(f"  {name:<32} {t:6.3f}")
        fixed = times["tick: set_input + step + value"] - times["the step function alone"]
        print(f"  {'fixed cost (tick - step function)':<32} {fixed:6.3f}")


if __name__ == "__main__":
    main()
