"""The native step function (issue 29): `Runtime(backend="c")` against the Python back
end on the same programs.

Run: python bench/native.py (a few minutes: the C of each program is compiled once, into
a fresh cache folder). The programs:

  - the scalar network of bench/scalar.py (its generator: `+ * min clamp if -` chained
    over the last 40 signals, 4 float inputs) at 1,000 and at 10,000 signals;
  - the 1,000 plans of bench/plans.py's workload 1 (each calls its own action, sleeps
    and counts; 6,000 state slots).

For each, timed in this process, interleaved (bench/timing.py, median of 7 rounds of
3,000, 1,000 and 300 cycles):

  (a) `rt.step()` once per cycle on a Runtime of each back end, with what a host pays
      per tick (the lock, the commit, the views), the figure the target is about;
  (b) the step function alone (`rt.step_function.fn`), its state threaded from call to
      call, Python's and the native one.

Before timing, both back ends run the program 20 cycles and must agree on every named
signal. Then the compile time of the 1,000-signal program: `compile_program` (the C
text), the build (cffi and the C compiler), and loading it from the cache (a new
process's cost when the program has been compiled before).

Target (DESIGN.md): the C step through Runtime(backend="c") at most 0.05x the Python
step per cycle.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

import plans
import scalar
from timing import interleaved

from grl import Runtime
from grl.backends.c import build as build_module
from grl.backends.c import compile_program

ROUNDS = 7
AGREE = 20  # cycles both back ends run before timing, compared signal by signal


def scalar_text(n: int) -> str:
    scalar.SIGNALS = n  # the generator reads the module's size
    try:
        return scalar.grl_text(scalar.network())
    finally:
        scalar.SIGNALS = 1000


def runtimes(text: str, setup) -> tuple[Runtime, Runtime, float]:
    """The program on each back end; the seconds Runtime(backend="c").eval took."""
    py = Runtime(dt=0.01)
    py.eval(text, "<bench native>")
    c = Runtime(dt=0.01, backend="c")
    started = time.perf_counter()
    c.eval(text, "<bench native>")
    took = time.perf_counter() - started
    if not hasattr(c.step_function.fn, "native"):
        raise SystemExit("the C back end fell back to Python on this program")
    for rt in (py, c):
        setup(rt)
    return py, c, took


def agree(py: Runtime, c: Runtime) -> None:
    names = py.names()
    for k in range(AGREE):
        py.step()
        c.step()
        for name in names:
            a, b = py.value(name), c.value(name)
            if not (a == b or (a != a and b != b)):
                raise SystemExit(f"cycle {k}: {name} is {a!r} in Python, {b!r} in C")


def steps(rt: Runtime):
    def run(n: int) -> None:
        step = rt.step
        for _ in range(n):
            step()

    return run


def alone(rt: Runtime):
    fn, inputs = rt.step_function.fn, list(rt._input_vec)
    start, first = rt._state_vec, rt.cycle

    def run(n: int) -> None:
        state = start
        for k in range(first, first + n):
            _, state = fn(inputs, state, k * 0.01, 0.01, k)

    return run


def measure(label: str, text: str, setup, cycles: int) -> dict:
    py, c, took = runtimes(text, setup)
    agree(py, c)
    med = interleaved(
        {
            "python rt.step": steps(py),
            "c rt.step": steps(c),
            "python fn": alone(py),
            "c fn": alone(c),
        },
        ROUNDS,
        cycles,
    )
    return {"label": label, "eval": took, **med}


def compile_times() -> dict:
    """The 1,000-signal program's C text, build and load from the cache."""
    rt = Runtime(dt=0.01)
    rt.eval(scalar_text(1000), "<bench native>")
    step = rt.step_function
    started = time.perf_counter()
    cpu = time.process_time()
    prog = compile_program(step, build_module.PREFIX, every_signal=True)
    text, text_cpu = time.perf_counter() - started, time.process_time() - cpu
    children = os.times()
    started = time.perf_counter()
    build_module.loaded.clear()
    build_module.load(prog)
    build = time.perf_counter() - started
    after = os.times()
    cc_cpu = (after.children_user + after.children_system) - (
        children.children_user + children.children_system
    )
    build_module.loaded.clear()  # as a new process finds it: in the cache folder
    started = time.perf_counter()
    build_module.load(prog)
    cached = time.perf_counter() - started
    return {
        "text": text,
        "text_cpu": text_cpu,
        "build": build,
        "cc_cpu": cc_cpu,
        "cached": cached,
        "lines": prog.source.count("\n"),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--skip-10000", action="store_true", help="only 1,000 signals and plans")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="grl-bench-native-") as cache:
        os.environ["GRL_CACHE"] = cache  # a fresh cache: every program compiled, then gone
        run(args.skip_10000)


def run(skip_10000: bool) -> None:

    c = compile_times()
    print(
        f"compile time, 1,000-signal scalar network ({c['lines']} lines of C):\n"
        f"  compile_program (the C text)      {c['text']:7.2f} s  ({c['text_cpu']:.2f} s CPU)\n"
        f"  build (cffi + cc)                 {c['build']:7.2f} s  "
        f"({c['cc_cpu']:.2f} s CPU in the compiler)\n"
        f"  load from the cache               {c['cached'] * 1e3:7.1f} ms"
    )

    def scalar_inputs(rt: Runtime) -> None:
        for i, v in enumerate([0.37, -1.25, 2.5, 40.0]):
            rt.set_input(f"in{i}", v)

    def warm_plans(rt: Runtime) -> None:
        rt.step(plans.WARM)  # the plans drifted apart, as bench/plans.py times them

    # cycles per timed run: enough that the C's run lasts milliseconds, not microseconds
    work = [("scalar, 1,000 signals", scalar_text(1000), scalar_inputs, 3000)]
    if not skip_10000:
        work.append(("scalar, 10,000 signals", scalar_text(10000), scalar_inputs, 1000))
    work.append((f"{plans.N:,} plans (bench/plans.py 1)", plans.grl_text(), warm_plans, 300))
    for label, text, setup, cycles in work:
        m = measure(label, text, setup, cycles)
        print(
            f"{label}: Runtime(backend='c').eval {m['eval']:.1f} s (link, C text, build or cache)\n"
            f"  rt.step()   python {m['python rt.step']:9.2f} us   c {m['c rt.step']:8.2f} us"
            f"   c/python = {m['c rt.step'] / m['python rt.step']:.3f}  (target <= 0.05)\n"
            f"  fn alone    python {m['python fn']:9.2f} us   c {m['c fn']:8.2f} us"
            f"   c/python = {m['c fn'] / m['python fn']:.3f}"
        )
        sys.stdout.flush()


if __name__ == "__main__":
    main()
