"""Benchmark of redefinition: one signal of a large program redefined, then one cycle.

Run: python bench/redefine.py (about a minute). For 1,000 and 10,000 signals it builds
a scalar network (`+ * min clamp if -` chained at random over the last 40 signals,
every 50th a `previous`), loads it with Runtime.eval and times, in this process:

  load       rt.eval of the whole program (read, evaluate, link, generate, compile);
  redefine   rt.eval of one define-signal (same type, a new constant) then rt.step();
  full       the same with the incremental path refused (a full relink), the baseline;
  new signal a define-signal of a new name then rt.step(), the same two ways;
  new input  the redefinition reading an input that no signal read before (the program
             with unread inputs declared first: each redefinition reads another), the
             same two ways, in a Runtime of its own; also in CPU time;
  cycle      the step function called directly, against the same program generated
             as one function (no chunks), interleaved: the cost of the chunks.

`python bench/redefine.py inputs` runs only the new-input case, at both sizes.

Then two programs with actions and plans (`python bench/redefine.py elements` runs
only these): the 1,000 signals with 100 plans that count, sleep and test one signal
each; and bench/plans.py's 1000 plans and 1000 actions (workload 1) with one input and
one signal put first, which every 10th plan's loop test reads. Timed: a plain signal
redefined then one cycle, one plan's body changed then one cycle, one action's
terminate-when changed then one cycle; each against the same with a full relink,
interleaved.

Medians of interleaved runs. Targets (issue 14): redefine <= 5 ms at 1,000 signals
and <= 15 ms at 10,000; load of 10,000 <= 1 s; cycle no slower than one function.
"""

from __future__ import annotations

import gc
import random
import statistics
import time

from grl import Runtime

try:
    from grl.compiler import assemble
except ImportError:  # a commit from before the chunks (a before/after comparison)
    assemble = None

OPS = [
    "(+ {a} {b})",
    "(* {a} 0.5)",
    "(min {a} {b})",
    "(clamp {a} -10.0 10.0)",
    "(if (< {a} {b}) {a} {b})",
    "(- {a} {b})",
]


def program(n: int, seed: int = 1) -> str:
    rnd = random.Random(seed)
    lines = ["(define-input speed 0.5)", "(define-input turn 0.0)"]
    names = ["speed", "turn"]
    for i in range(n):
        a, b = rnd.choice(names[-40:]), rnd.choice(names[-40:])
        e = f"(previous {a} 0.0)" if i % 50 == 49 else rnd.choice(OPS).format(a=a, b=b)
        lines.append(f"(define-signal x{i} {e})")
        names.append(f"x{i}")
    return "\n".join(lines) + "\n"


def median_ms(xs: list[float]) -> float:
    return statistics.median(xs) * 1e3


def per_cycle_us(fn, inp, st, cycles: int = 100) -> float:
    t = time.perf_counter()
    for c in range(cycles):
        fn(inp, st, c * 0.01, 0.01, c)
    return (time.perf_counter() - t) / cycles * 1e6


def time_new(rt: Runtime, n: int, repeat: int) -> str:
    """A new signal defined then one cycle, incremental and full, interleaved."""
    mid = n // 2
    added, added_full = [], []
    for i in range(repeat):  # a new signal, then one cycle: the same two ways
        for times, incremental in ((added, True), (added_full, False)):
            if not incremental:
                rt._linker = None
            gc.collect()
            t = time.perf_counter()
            rt.eval(f"(define-signal new{i}{'i' * incremental} (+ x{n - 1} x{mid} 0.5))")
            rt.step()
            times.append(time.perf_counter() - t)
    return f"new signal + cycle {median_ms(added):.2f} ms (full {median_ms(added_full):.1f} ms)"


def time_new_input(n: int, repeat: int) -> str:
    """One signal redefined to read an input no signal read before, then one cycle,
    incremental and full, interleaved; in a Runtime of its own (program(n) with unread
    inputs u0, u1, ... declared first). Wall time, and the process's CPU time (what a
    loaded machine's other processes do not add to)."""
    unread = "".join(f"(define-input u{k} {k + 0.25!r})\n" for k in range(2 * repeat))
    rt = Runtime()
    rt.eval(unread + program(n), f"<{n} signals, unread inputs>")
    rt.step()
    mid = n // 2
    inc, full, inc_cpu = [], [], []
    taken = 0
    for i in range(repeat):
        for times, incremental in ((inc, True), (full, False)):
            if not incremental:
                rt._linker = None
            before = rt._linker
            k = 2 * i + (not incremental)  # u{k}: read by no signal until now
            gc.collect()
            c = time.process_time()
            t = time.perf_counter()
            rt.eval(f"(define-signal x{mid} (+ x{mid - 1} u{k}))")
            rt.step()
            times.append(time.perf_counter() - t)
            if incremental:
                inc_cpu.append(time.process_time() - c)
            taken += incremental and rt.step_function.incremental and rt._linker is before
            assert rt.value(f"x{mid}") == rt.value(f"x{mid - 1}") + k + 0.25
    return (
        f"new input read + cycle {median_ms(inc):.2f} ms (CPU {median_ms(inc_cpu):.2f} ms; "
        f"{taken}/{repeat} incremental; full {median_ms(full):.1f} ms)"
    )


def run(n: int, repeat: int) -> None:
    text = program(n)
    loads = []
    for _ in range(3 if n > 2000 else 5):
        gc.collect()
        rt = Runtime()
        t = time.perf_counter()
        rt.eval(text, f"<{n} signals>")
        loads.append(time.perf_counter() - t)
    rt.step()
    mid = n // 2
    redefine, full = [], []
    for i in range(repeat):  # interleaved: incremental, then the full relink
        for times, incremental in ((redefine, True), (full, False)):
            if not incremental:
                rt._linker = None  # the incremental path needs the linker: refused
            gc.collect()
            t = time.perf_counter()
            rt.eval(f"(define-signal x{mid} (+ x{mid - 1} {i + 0.5 * incremental!r}))")
            rt.step()
            times.append(time.perf_counter() - t)
    assert rt.value(f"x{mid}") == rt.value(f"x{mid - 1}") + repeat - 1
    if assemble is None:
        fn, inp, st = rt.step_function.fn, rt._input_vec, rt._state_vec
        cycle = statistics.median(per_cycle_us(fn, inp, st) for _ in range(max(repeat, 7)))
        print(
            f"{n:6} signals: load {median_ms(loads):7.1f} ms; redefine + cycle "
            f"{median_ms(redefine):6.2f} ms (no incremental path: the same as full "
            f"{median_ms(full):7.1f} ms); {time_new(rt, n, repeat)}; "
            f"{time_new_input(n, repeat)}; cycle {cycle:7.1f} us"
        )
        return
    from grl.compiler.generate import generate
    from grl.compiler.incremental import Linker
    from grl.reader import read_all

    parts: dict[str, list[float]] = {"read": [], "link": [], "generate": []}
    for _ in range(3):  # what the load is made of (the rest: evaluating the forms)
        gc.collect()
        t0 = time.perf_counter()
        read_all(text, "<parts>")
        t1 = time.perf_counter()
        net = Linker(rt.table, rt.clocks).link()
        t2 = time.perf_counter()
        generate(net)
        t3 = time.perf_counter()
        for k, dt in zip(parts, (t1 - t0, t2 - t1, t3 - t2)):
            parts[k].append(dt)
    made_of = ", ".join(f"{k} {median_ms(v):.0f}" for k, v in parts.items())
    chunks = len(rt.step_function.assembly.chunking.chunks)
    chunked = rt.step_function
    saved = assemble.CHUNK
    assemble.CHUNK = 10**9
    try:
        one = Runtime()
        one.eval(text, f"<{n} signals, one function>")
    finally:
        assemble.CHUNK = saved
    one.eval(f"(define-signal x{mid} (+ x{mid - 1} {float(repeat - 1)!r}))")
    inp, st = rt._input_vec, rt._state_vec
    a_vals, _ = chunked.fn(inp, st, 0.0, 0.01, 0)
    b_vals, _ = one.step_function.fn(inp, st, 0.0, 0.01, 0)
    for name, i in chunked.roots.items():  # the same values, name by name
        assert a_vals[i] == b_vals[one.step_function.roots[name]], name
    ca, cb = [], []
    for _ in range(max(repeat, 7)):
        ca.append(per_cycle_us(chunked.fn, inp, st))
        cb.append(per_cycle_us(one.step_function.fn, inp, st))
    new = time_new(rt, n, repeat)  # (after the cycles: they compare the same program)
    new += "; " + time_new_input(n, repeat)
    print(
        f"{n:6} signals, {chunks} chunks: load {median_ms(loads):7.1f} ms; "
        f"redefine + cycle {median_ms(redefine):6.2f} ms (full relink "
        f"{median_ms(full):7.1f} ms, x{median_ms(full) / median_ms(redefine):.0f}); {new}; "
        f"cycle {statistics.median(ca):7.1f} us chunked vs {statistics.median(cb):7.1f} us "
        f"one function ({statistics.median(ca) / statistics.median(cb):.3f}); "
        f"the load: {made_of} ms, the rest evaluating the forms"
    )


def with_plans(n: int, plans: int) -> str:
    """program(n) and `plans` plans, plan i reading x{10 i} in its loop."""
    out = [program(n)]
    for i in range(plans):
        out.append(
            f"(define-register c{i} 0)\n(define-plan (p{i}) (while #t (set! c{i} (+ c{i} 1))"
            f" (sleep 25) (when (> x{10 * i % n} 0.0) (set! c{i} 0))))\n(start (p{i}))"
        )
    return "\n".join(out) + "\n"


def plans_program() -> str:
    """bench/plans.py's workload 1 with a signal that every 10th plan's loop reads."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parent))
    import plans

    text = "(define-input gain 1.0)\n(define-signal level (* gain 2.0))\n" + plans.grl_text()
    for i in range(0, plans.N, 10):  # each reads level: (< n_i 1000000) → ... level
        text = text.replace(f"(while (< n{i} 1000000)", f"(while (< n{i} (* level 500000))", 1)
    return text


def run_elements(label: str, text: str, redefinition, repeat: int) -> None:
    rt = Runtime()
    t = time.perf_counter()
    rt.eval(text, f"<{label}>")
    load = time.perf_counter() - t
    rt.step()
    inc, full = [], []
    taken = 0
    for i in range(repeat):
        for times, incremental in ((inc, True), (full, False)):
            if not incremental:
                rt._linker = None
            before = rt._linker
            gc.collect()
            t = time.perf_counter()
            rt.eval(redefinition(i, incremental))
            rt.step()
            times.append(time.perf_counter() - t)
            taken += incremental and rt._linker is before  # (a full relink: a new linker)
    print(
        f"{label}: load {load * 1e3:.0f} ms; redefine + cycle {median_ms(inc):6.2f} ms "
        f"({taken}/{repeat} incremental) against the full relink {median_ms(full):7.1f} ms "
        f"(x{median_ms(full) / median_ms(inc):.0f})"
    )


def elements(repeat: int) -> None:
    mid = 500
    run_elements(
        "1,000 signals + 100 plans",
        with_plans(1000, 100),
        lambda i, inc: f"(define-signal x{mid} (+ x{mid - 1} {i + 0.5 * inc!r}))",
        repeat,
    )
    text = plans_program()
    run_elements(
        "bench/plans.py's 1000 plans + 1000 actions",
        text,
        lambda i, inc: f"(define-signal level (* gain {2.0 + i + 0.5 * inc!r}))",
        repeat,
    )
    # one plan's body changed (its sleep), one action's terminate-when: bench/plans.py's
    # p501 and a501, each redefinition a new constant
    run_elements(
        "the same, redefine one plan",
        text,
        lambda i, inc: (
            f"(define-plan (p501)\n  (while (< n501 1000000)\n    (a501 (+ cycle 2))\n"
            f"    (sleep {20 + 2 * i + inc})\n    (set! n501 (+ n501 1))))"
        ),
        repeat,
    )
    run_elements(
        "the same, redefine one action",
        text,
        lambda i, inc: (
            f"(define-action (a501 (until 0)) (terminate-when (>= cycle (+ until {2 * i + inc})))"
            " (* until 2))"
        ),
        repeat,
    )


def main() -> None:
    import os
    import sys

    print(f"load average {os.getloadavg()[0]:.1f}")
    if sys.argv[1:] == ["inputs"]:
        for n, repeat in ((1000, 9), (10000, 7)):
            print(f"{n:6} signals: {time_new_input(n, repeat)}")
        return
    if sys.argv[1:] != ["elements"]:
        run(1000, 9)
        run(10000, 7)
    elements(7)


if __name__ == "__main__":
    main()
