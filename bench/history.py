"""Benchmark of the history (issue 26): what keeping 60 s of cycles costs per cycle.

Run: python bench/history.py (about five minutes on a loaded machine; --quick: about a
minute). Four programs, each loaded into three Runtimes in this process, alike but for
the history:

  scalar     bench/scalar.py's 1000 scalar signals (no state: the cheapest cycle, so
             the history's fixed cost per cycle is the largest share of it);
  block      bench/step.py's 1000 signals (vector inputs, 28 state slots);
  plans      bench/redefine.py's 1000 signals with 100 plans that count, sleep and test
             a signal (a state vector of a few hundred slots);
  plans.py   bench/plans.py's workload 1, 1000 plans and 1000 actions (thousands of
             slots: the largest state copied each cycle).

`on` keeps a history (`keep_history(60, hz=20)`: 1200 frames, a robot's 20 Hz), `off`
keeps none, `off'` keeps none either: the A/A control, whose ratio to `off` is the
noise of the measurement. Each is first run until the history is full (the steady
state: each cycle kept drops the oldest), then `rt.step()` cycles are timed in
interleaved rounds (each Runtime once per round, every other round in reverse order,
gc.collect() before each run); a round's ratio is on/off, and the figure is the median
of the rounds' ratios. Each run is timed in CPU time (time.process_time) as well as
wall time: on this 2-core machine shared with other engineers' test runs, wall time
also counts the time the process waited for a core, which moved the control's time by
up to a factor of 2 in short trial runs; CPU time moves less. Then the hook's own work
alone (a Frame of tuple copies of the two vectors, kept in a full History: what
`_run_cycle` adds), in CPU time on the same vectors: the added cost without the noise
of a whole cycle. Target (issue 26, issue 28): on/off <= 1.10 at 1,000 signals.

Then, on the `on` Runtime of each program: History.memory() (the estimate, an upper
bound) against what one more frame keeps allocated (tracemalloc: the growth from 150 to
300 frames kept, per frame); `history.at(c, name)` for a cycle not cached (each call
another cycle, so each runs that cycle's step function again), the same for an
expression over two signals; `history.why(name, c)` for a cycle not cached and
`history.whatif()` over the whole history (1200 cycles through the same program).
"""

from __future__ import annotations

import argparse
import gc
import os
import statistics
import time
import tracemalloc

import numpy as np
import plans
import redefine
import scalar
import step

from grl import Runtime
from grl.runtime.history import Frame, History

DT = 0.01
SECONDS, HZ = 60.0, 20.0  # 1200 frames
LOOKUPS = 50  # history.at / why calls timed, each at another cycle


def scalar_program() -> tuple[str, dict, str]:
    values = {f"in{i}": v for i, v in enumerate([0.37, -1.25, 2.5, 40.0])}
    return scalar.grl_text(scalar.network()), values, "x999"


def block_program() -> tuple[str, dict, str]:
    inputs, sigs = step.network()
    rng = np.random.default_rng(7)
    values: dict = {f"sonar{i}": rng.uniform(100.0, 3000.0, 16) for i in range(step.SONARS)}
    values.update(speed=0.4, turn=0.1)
    return step.grl_text(inputs, sigs), values, "speedout"


def plans_program() -> tuple[str, dict, str]:
    return redefine.with_plans(1000, 100), {"speed": 0.5, "turn": 0.1}, "x999"


def workload1_program() -> tuple[str, dict, str]:
    return plans.grl_text(), {}, "n0"


PROGRAMS = {
    "scalar (1000 signals)": scalar_program,
    "block (1000 signals, bench/step.py)": block_program,
    "1000 signals + 100 plans": plans_program,
    "bench/plans.py workload 1": workload1_program,
}


def load(text: str, values: dict, label: str) -> Runtime:
    rt = Runtime(dt=DT)
    rt.eval(text, f"<{label}>")
    for name, v in values.items():
        rt.set_input(name, v)
    return rt


def timed(run, cycles: int) -> tuple[float, float]:
    """(CPU, wall) microseconds per cycle of one run of `cycles` cycles."""
    gc.collect()
    c, w = time.process_time(), time.perf_counter()
    run(cycles)
    return (
        (time.process_time() - c) / cycles * 1e6,
        (time.perf_counter() - w) / cycles * 1e6,
    )


def measure(label: str, make, rounds: int, cycles: int) -> dict:
    text, values, name = make()
    on, off, off2 = (load(text, values, label) for _ in range(3))
    history = on.keep_history(SECONDS, hz=HZ)
    assert history is not None
    for rt in (on, off, off2):  # to the steady state: the history full
        rt.step(history.capacity + 50)
    assert len(history.frames) == history.capacity
    runs = {"off": off.step, "on": on.step, "off2": off2.step}
    cpu: dict[str, list[float]] = {k: [] for k in runs}
    wall: dict[str, list[float]] = {k: [] for k in runs}
    for i in range(rounds):  # one round: each once, in turn; every other round reversed
        for k, run in list(runs.items())[:: 1 if i % 2 == 0 else -1]:
            c, w = timed(run, cycles)
            cpu[k].append(c)
            wall[k].append(w)
    assert on.value(name) == off.value(name)  # the same program, the same values

    def ratio(times: dict, a: str, b: str) -> float:  # the median of the rounds' ratios
        return statistics.median(x / y for x, y in zip(times[a], times[b]))

    return {
        "label": label,
        "name": name,
        "rt": on,
        "slots": len(on.step_function.slots),
        "inputs": len(on.step_function.network.inputs),
        "cpu": {k: statistics.median(v) for k, v in cpu.items()},
        "wall": {k: statistics.median(v) for k, v in wall.items()},
        "ratio": ratio(cpu, "on", "off"),
        "control": ratio(cpu, "off2", "off"),
        "wall ratio": ratio(wall, "on", "off"),
        "wall control": ratio(wall, "off2", "off"),
        "hook": hook_alone(on, rounds, cycles),
    }


def hook_alone(rt: Runtime, rounds: int, cycles: int) -> float:
    """CPU microseconds of the hook's own work (what `_run_cycle` does when `history` is
    set: a Frame of tuple copies of the vectors, kept in a full history), the median of
    `rounds` runs of `cycles`; on a History of its own, so `rt`'s stays as it was."""
    h = rt.history
    assert h is not None
    mine = History(h.capacity, rt)
    step, inputs, state, generation = rt.step_function, rt._input_vec, rt._state_vec, 0

    def run(n: int) -> None:
        for c in range(n):
            mine.keep(Frame(c, c * DT, DT, tuple(inputs), tuple(state), step, generation))

    run(h.capacity)  # full: each frame kept drops the oldest
    return statistics.median(timed(run, cycles)[0] for _ in range(rounds))


def kept_per_frame(rt: Runtime, frames: int) -> float:
    """Bytes one more frame keeps allocated (tracemalloc): a fresh history of 2 x
    `frames` cycles, the growth from `frames` kept to 2 x `frames` kept, per frame (what
    starting a history allocates once is not in it). tracemalloc slows every
    allocation, so a sample, not the 1200 frames."""
    rt.keep_history(None)
    h = rt.keep_history(2 * frames * DT)  # at 1/dt: 2 x `frames` cycles
    assert h is not None and h.capacity == 2 * frames
    gc.collect()
    tracemalloc.start()
    rt.step(frames)
    h._computed = None  # not part of the frames: the cache of one cycle computed again
    gc.collect()
    half = tracemalloc.get_traced_memory()[0]
    rt.step(frames)
    gc.collect()
    full = tracemalloc.get_traced_memory()[0]
    tracemalloc.stop()
    assert len(h.frames) == 2 * frames
    return (full - half) / frames


def lookups(rt: Runtime, name: str, other: str) -> dict:
    """ms per history.at (a cycle not cached), at of an expression, why; whatif once."""
    h = rt.history
    assert h is not None
    first, last = h.span() or (0, 0)
    cycles = [first + k * (last - first) // LOOKUPS for k in range(LOOKUPS)]

    def each(fn) -> float:
        times = []
        for c in cycles:
            h._computed = None  # a cycle not cached, whatever the last call was
            t = time.perf_counter()
            fn(c)
            times.append(time.perf_counter() - t)
        return statistics.median(times) * 1e3

    assert h.at(last, name) == rt.value(name)  # the last cycle again, exactly
    out = {
        "at": each(lambda c: h.at(c, name)),
        "at expr": each(lambda c: h.at(c, f"(+ {name} {other})")),
        "why": each(lambda c: h.why(name, c)),
    }
    gc.collect()
    t = time.perf_counter()
    w = h.whatif()
    out["whatif"] = (time.perf_counter() - t) * 1e3
    assert w.differs_at is None  # the same program: nothing differs
    out["whatif cycles"] = w.last - w.first + 1
    return out


def loadavg() -> str:
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="one short run of each")
    ap.add_argument("--rounds", type=int, help="interleaved rounds (default 41)")
    args = ap.parse_args()
    rounds, cycles, sample = (7, 100, 25) if args.quick else (41, 200, 150)
    rounds = args.rounds or rounds
    t_all = time.perf_counter()
    print(f"load average before: {loadavg()}")
    print(
        f"history: keep_history({SECONDS:g}, hz={HZ:g}); {rounds} interleaved rounds of "
        f"{cycles} rt.step() cycles; medians; on/off is the median of the rounds' ratios, "
        "off'/off the same for the control (no history either)"
    )
    results = []
    for label, make in PROGRAMS.items():
        r = measure(label, make, rounds, cycles)
        results.append(r)
        us, wall = r["cpu"], r["wall"]
        print(
            f"{label}: {r['inputs']} inputs, {r['slots']} state slots\n"
            f"  CPU  off {us['off']:.1f}, on {us['on']:.1f}, off' {us['off2']:.1f} us/cycle; "
            f"on/off {r['ratio']:.3f} (target <= 1.10), control off'/off {r['control']:.3f}\n"
            f"  wall off {wall['off']:.1f}, on {wall['on']:.1f}, off' {wall['off2']:.1f} "
            f"us/cycle; on/off {r['wall ratio']:.3f}, control {r['wall control']:.3f}\n"
            f"  the hook alone {r['hook']:.2f} us/cycle CPU: "
            f"(off + hook)/off = {(us['off'] + r['hook']) / us['off']:.3f}"
        )
    for r in results:
        rt = r["rt"]
        h = rt.history
        estimate, frames = h.memory(), len(h.frames)
        other = "x998" if r["name"] == "x999" else "turnout" if r["name"] == "speedout" else "n1"
        q = lookups(rt, r["name"], other)
        kept = kept_per_frame(rt, sample)
        print(
            f"{r['label']}: {frames} frames: memory() {estimate / 2**20:.2f} MiB; kept "
            f"(tracemalloc, frames {sample} to {2 * sample}) {kept:.0f} B/frame, "
            f"{kept * frames / 2**20:.2f} MiB for {frames}\n"
            f"  at(c, {r['name']}) {q['at']:.3f} ms, at(c, (+ {r['name']} {other})) "
            f"{q['at expr']:.3f} ms, why({r['name']}, c) {q['why']:.3f} ms (medians of "
            f"{LOOKUPS} cycles not cached); whatif() {q['whatif']:.0f} ms over "
            f"{q['whatif cycles']} cycles"
        )
    print(f"load average after: {loadavg()}")
    print(f"total {time.perf_counter() - t_all:.0f} s")


if __name__ == "__main__":
    main()
