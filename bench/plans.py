"""Benchmark of 1000 plans running at once, against the same FSMs hand-written in Python.

Run: python bench/plans.py (about two minutes). Three workloads, each of N = 1000 plans.

(1) Each plan i calls its own action, sleeps and counts, for ever:

    (define-register n_i 0)
    (define-action (a_i (until 0)) (terminate-when (>= cycle until)) (* until 2))
    (define-plan (p_i)
      (while (< n_i 1000000)
        (a_i (+ cycle k_i))          ; k_i = 1 + i mod 5: the action runs k_i cycles
        (sleep ms_i)                 ; ms_i = 10 * (1 + i mod 7)
        (set! n_i (+ n_i 1))))
    (start (p_i))

so the plans drift apart and every state of the FSM is being executed by some plan in
every cycle.

(2) Each plan counts and sleeps (issue 14's workload):

    (define-register r_i 0)
    (define-plan (q_i) (while #t (set! r_i (+ r_i 1)) (sleep 25)))
    (start (q_i))

(3) Each plan sleeps a staggered while, then counts once every PERIOD = 400 cycles
(issue 28's "1000 plans of which 10 are awake per cycle"):

    (define-register w_i 0)
    (define-plan (z_i) (sleep 10 * (i mod 400))
      (while #t (set! w_i (+ w_i 1)) (sleep 3960)))
    (start (z_i))

so a plan has something to do in 4 cycles of 400 (the test, the count, the arm, the
cycle its sleep ends): about 10 plans a cycle. It is timed from cycle PERIOD on.

Timed in this process, interleaved (one run of each in turn, ROUNDS rounds, the median
of each), threading each one's own state from cycle to cycle:

  (a) the generated step function (`rt.step_function.fn`) called directly, and
      `rt.step()` to show the runtime's own overhead per cycle (workload 1);
  (b) the anchor of workload 1: the same FSMs and actions hand-written in Python as a
      person would (one loop over the plans, the state in lists copied once per cycle,
      one `if`/`elif` per state), with the same semantics: every read sees the
      committed state (SPEC §7), every write goes to the next state, an action's
      self-update first and its plan's writes after; it returns the same values (each
      n_i, each action's activation and motor vector, each plan's running flag);
  (c) the lean anchor, of every workload: the same FSMs with the state updated in
      place (each plan reads what it needs of its committed state into locals first,
      so no copy is needed), every plan checked every cycle, returning the same values.

Each hand-written version gives the same counts, triggers and arguments as the
generated code, cycle by cycle (checked below). Targets: (1) a/b <= 1.5 (DESIGN.md);
(2) a/c <= 1.0 (issue 28; 1.3 in issue 14); (3) a/c <= 0.2 (issue 28). `--cpu` times
this process's CPU time instead of wall time, steadier when the machine is loaded.

`--save DIR` writes the generated step functions' source and the state each run starts
from; `--against DIR` also times step functions saved so by another commit (the same
programs, each from its own saved state), interleaved with the rest, for before/after
figures.
"""

from __future__ import annotations

import argparse
import gc
import os
import pickle
import statistics
import time
from pathlib import Path

from grl import Runtime

N = int(os.environ.get("GRL_BENCH_N", "1000"))
DT = 0.01
WARM = 100  # cycles run before timing, so the plans have drifted apart
CYCLES = 300  # per timed run
ROUNDS = 7  # interleaved rounds: one timed run of each per round; medians reported
LIMIT = 1_000_000


def k_of(i: int) -> int:
    return 1 + i % 5


def ms_of(i: int) -> int:
    return 10 * (1 + i % 7)


def grl_text() -> str:
    """Workload 1."""
    out = []
    for i in range(N):
        out.append(f"""(define-register n{i} 0)
(define-action (a{i} (until 0)) (terminate-when (>= cycle until)) (* until 2))
(define-plan (p{i})
  (while (< n{i} {LIMIT})
    (a{i} (+ cycle {k_of(i)}))
    (sleep {ms_of(i)})
    (set! n{i} (+ n{i} 1))))
(start (p{i}))""")
    return "\n".join(out) + "\n"


# --- (b) the anchor: the FSMs hand-written ----------------------------------------------

IDLE, TEST, CALL, WAIT, ARM, SLEEP, SET = range(-1, 6)


class HandWritten:
    """The 1000 plans and actions as plain Python: state in lists, one loop."""

    def __init__(self) -> None:
        self.k = [k_of(i) for i in range(N)]
        self.ms = [float(ms_of(i)) for i in range(N)]

    def initial(self) -> tuple:
        # n, action trigger, action until, plan trigger, plan state, sleep deadline
        return ([0] * N, [False] * N, [0] * N, [True] * N, [IDLE] * N, [0.0] * N)

    def step(self, st: tuple, t: float, cycle: int) -> tuple:
        n, trig, until, ptrig, state, deadline = st
        n2, trig2, until2, ptrig2, state2, deadline2 = (
            n[:],
            trig[:],
            until[:],
            ptrig[:],
            state[:],
            deadline[:],
        )
        k, ms = self.k, self.ms
        now = t * 1000.0
        values = []
        for i in range(N):
            values += (n[i], trig[i], until[i] * 2, ptrig[i])
            # the action's self-update
            if trig[i]:
                if cycle >= until[i]:
                    trig2[i] = False
            # the plan: one state per cycle
            s = state[i]
            if not ptrig[i]:
                if s != IDLE:
                    state2[i] = IDLE
                    if s == WAIT:
                        trig2[i] = False
                continue
            if s == IDLE:
                s = state2[i] = TEST
            if s == TEST:
                if n[i] < LIMIT:
                    state2[i] = CALL
                else:
                    state2[i] = IDLE
                    ptrig2[i] = False
            elif s == CALL:
                trig2[i] = True
                until2[i] = cycle + k[i]
                state2[i] = WAIT
            elif s == WAIT:
                if not trig[i]:
                    state2[i] = ARM
            elif s == ARM:
                deadline2[i] = now + ms[i]
                state2[i] = SLEEP
            elif s == SLEEP:
                if now >= deadline[i] - 1e-6:
                    state2[i] = SET
            elif s == SET:
                n2[i] = n[i] + 1
                state2[i] = TEST
        return values, (n2, trig2, until2, ptrig2, state2, deadline2)


class Lean:
    """Workload 1's plans and actions updated in place: each plan reads what it needs of
    its committed state into locals before it writes, so there is nothing to copy."""

    def __init__(self) -> None:
        self.k = [k_of(i) for i in range(N)]
        self.ms = [float(ms_of(i)) for i in range(N)]

    def initial(self) -> tuple:
        return HandWritten.initial(self)

    def step(self, st: tuple, t: float, cycle: int) -> tuple:
        n, trig, until, ptrig, state, deadline = st
        k, ms = self.k, self.ms
        now = t * 1000.0
        values = []
        for i in range(N):
            ni, ti, ui, pi = n[i], trig[i], until[i], ptrig[i]
            values += (ni, ti, ui * 2, pi)
            if ti and cycle >= ui:  # the action's self-update
                trig[i] = False
            s = state[i]
            if not pi:
                if s != IDLE:
                    state[i] = IDLE
                    if s == WAIT:
                        trig[i] = False
                continue
            if s == IDLE:
                s = state[i] = TEST
            if s == TEST:
                if ni < LIMIT:
                    state[i] = CALL
                else:
                    state[i] = IDLE
                    ptrig[i] = False
            elif s == CALL:
                trig[i] = True
                until[i] = cycle + k[i]
                state[i] = WAIT
            elif s == WAIT:
                if not ti:
                    state[i] = ARM
            elif s == ARM:
                deadline[i] = now + ms[i]
                state[i] = SLEEP
            elif s == SLEEP:
                if now >= deadline[i] - 1e-6:
                    state[i] = SET
            elif s == SET:
                n[i] = ni + 1
                state[i] = TEST
        return values, st


# --- workload 2 --------------------------------------------------------------------------


def counter_text() -> str:
    """Workload 2."""
    out = []
    for i in range(N):
        out.append(
            f"(define-register r{i} 0)\n"
            f"(define-plan (q{i}) (while #t (set! r{i} (+ r{i} 1)) (sleep 25)))\n"
            f"(start (q{i}))"
        )
    return "\n".join(out) + "\n"


class LeanCounter:
    """Workload 2 updated in place: test (always true), count, arm the sleep, sleep."""

    def initial(self) -> tuple:
        # r, plan trigger, plan state, sleep deadline
        return ([0] * N, [True] * N, [IDLE] * N, [0.0] * N)

    def step(self, st: tuple, t: float, cycle: int) -> tuple:
        r, ptrig, state, deadline = st
        now = t * 1000.0
        values = []
        for i in range(N):
            ri, pi = r[i], ptrig[i]
            values += (ri, pi)
            s = state[i]
            if not pi:
                if s != IDLE:
                    state[i] = IDLE
                continue
            if s == IDLE:
                s = state[i] = TEST
            if s == SLEEP:
                if now >= deadline[i]:
                    state[i] = TEST
            elif s == TEST:
                state[i] = SET
            elif s == SET:
                r[i] = ri + 1
                state[i] = ARM
            elif s == ARM:
                deadline[i] = now + 25.0 - 1e-6
                state[i] = SLEEP
        return values, st


# --- workload 3 --------------------------------------------------------------------------

PERIOD = 400  # cycles from one count of a plan of workload 3 to its next
NAP = (PERIOD - 4) * 10  # ms: the sleep between counts (the loop's other states: 4 cycles)


def napper_text() -> str:
    """Workload 3: each plan sleeps a staggered while, then counts once every PERIOD
    cycles, so about 4 * N / PERIOD plans have something to do in a cycle (10 of 1000)."""
    out = []
    for i in range(N):
        out.append(
            f"(define-register w{i} 0)\n"
            f"(define-plan (z{i}) (sleep {10 * (i % PERIOD)})"
            f" (while #t (set! w{i} (+ w{i} 1)) (sleep {NAP})))\n"
            f"(start (z{i}))"
        )
    return "\n".join(out) + "\n"


NAP0, WAKE0 = 6, 7  # workload 3's first sleep: arm, wait (the rest: TEST .. SLEEP)


class LeanNapper:
    """Workload 3 updated in place, every plan checked every cycle (as a careful person
    writes it without a timer structure): the first sleep, then test (always true),
    count, arm the sleep, sleep."""

    def __init__(self) -> None:
        self.first = [10.0 * (i % PERIOD) for i in range(N)]

    def initial(self) -> tuple:
        # w, plan trigger, plan state, sleep deadline
        return ([0] * N, [True] * N, [IDLE] * N, [0.0] * N)

    def step(self, st: tuple, t: float, cycle: int) -> tuple:
        w, ptrig, state, deadline = st
        first = self.first
        now = t * 1000.0
        values = []
        for i in range(N):
            wi, pi = w[i], ptrig[i]
            values += (wi, pi)
            s = state[i]
            if not pi:
                if s != IDLE:
                    state[i] = IDLE
                continue
            if s == IDLE:
                s = state[i] = NAP0
            if s == SLEEP or s == WAKE0:
                if now >= deadline[i]:
                    state[i] = TEST
            elif s == TEST:
                state[i] = SET
            elif s == SET:
                w[i] = wi + 1
                state[i] = ARM
            elif s == ARM:
                deadline[i] = now + NAP - 1e-6
                state[i] = SLEEP
            elif s == NAP0:
                deadline[i] = now + first[i] - 1e-6
                state[i] = WAKE0
        return values, st


# --- measuring -------------------------------------------------------------------------


def interleaved(runs: dict, rounds: int = ROUNDS, clock=time.perf_counter) -> dict[str, float]:
    """`runs`: name → a function making a fresh run of `n` cycles. One timed run of
    CYCLES cycles of each in turn, `rounds` rounds; the median of each, us per cycle
    (of wall time, or of this process's CPU time with `clock=time.process_time`)."""
    times: dict[str, list[float]] = {name: [] for name in runs}
    for _ in range(rounds):
        for name, make in runs.items():
            run = make()
            gc.collect()
            t = clock()
            run(CYCLES)
            times[name].append((clock() - t) / CYCLES * 1e6)
    return {name: statistics.median(ts) for name, ts in times.items()}


def generated_run(fn, inp, st0, warm: int = WARM):
    def make():
        def run(n: int) -> None:
            st = st0
            for c in range(warm, warm + n):
                st = fn(inp, st, c * DT, DT, c)[1]

        return run

    return make


def hand_run(hw, st0, warm: int = WARM):
    """A run from a copy of `st0` (the lean versions update it in place), from cycle
    `warm` on."""

    def make():
        st = tuple(x[:] for x in st0)

        def run(n: int) -> None:
            s = st
            for c in range(warm, warm + n):
                s = hw.step(s, c * DT, c)[1]

        return run

    return make


def step_run(rt: Runtime, st0: list, warm: int = WARM):
    """`rt.step()` from the state and cycle generated_run's runs start from: the runtime
    is put back there before each run (continuing from where it was, it timed later
    cycles, whose plans are in other states, than the step function's runs do)."""

    def make():
        rt._state_vec = list(st0)
        rt.cycle = warm
        return rt.step

    return make


def slots_of(rt: Runtime, names: list[list]) -> list[tuple[int, ...]]:
    """For each plan, the state slots of the registers named (signals of the table)."""
    sf = rt.step_function
    where = {}
    for j, s in enumerate(sf.slots):
        where.setdefault(s.key[0], j)
    return [tuple(where[sf.network.node_of(sig).key] for sig in regs) for regs in names]


def workload1_registers(rt: Runtime) -> list[list]:
    cells = rt.table.cells
    out = []
    for i in range(N):
        a = cells[f"a{i}"].definition.action
        out.append(
            [
                cells[f"n{i}"].definition,
                a.trigger,
                a.args["until"],
                cells[f"p{i}"].definition.trigger,
            ]
        )
    return out


def workload2_registers(rt: Runtime, r: str = "r", q: str = "q") -> list[list]:
    cells = rt.table.cells
    return [[cells[f"{r}{i}"].definition, cells[f"{q}{i}"].definition.trigger] for i in range(N)]


def check_same(rt: Runtime, hws: list, regs: list[tuple[int, ...]], cycles: int) -> tuple:
    """Run the generated code and each hand-written version `cycles` cycles from the
    start; compare every register of `regs` (slots per plan; the hand-written state
    holds them as its first lists, in that order) in every cycle. Returns the states
    after, and the sum of the first register (the loop iterations done)."""
    sf = rt.step_function
    st = [s.init for s in sf.slots]
    for *_, jp in regs:  # what the top-level (start (p_i)) does before cycle 0
        st[jp] = True
    hsts = [hw.initial() for hw in hws]
    for c in range(cycles):
        _, st = sf.fn([], st, c * DT, DT, c)
        for k, hw in enumerate(hws):
            _, hsts[k] = hw.step(hsts[k], c * DT, c)
        for i, js in enumerate(regs):
            got = tuple(st[j] for j in js)
            for hw, hst in zip(hws, hsts):
                want = tuple(hst[m][i] for m in range(len(js)))
                if got != want:
                    name = type(hw).__name__
                    raise AssertionError(f"cycle {c}, plan {i}: generated {got}, {name} {want}")
    return st, hsts, sum(st[js[0]] for js in regs)


def load(text: str, name: str) -> tuple[Runtime, float]:
    rt = Runtime(dt=DT)
    t = time.perf_counter()
    rt.eval(text, name)
    return rt, time.perf_counter() - t


def saved(directory: str, name: str, like, st, warm: int = WARM):
    """The step function saved by `--save` in `directory` (another commit's), bound to
    the namespace of `like` (this one's), as a run: from the state saved with it (its
    own slots, after the same warm-up), or from `st` if none was saved."""
    ns = dict(like.__globals__)
    source = (Path(directory) / f"{name}.py").read_text()
    exec(compile(source, f"<{name} saved>", "exec"), ns)  # our own output
    state = Path(directory) / f"{name}.state"
    if state.exists():
        st = pickle.loads(state.read_bytes())  # our own output
    return generated_run(ns["__grl_step"], [], st, warm)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--save", help="write the generated step functions' source here")
    ap.add_argument(
        "--against",
        action="append",
        default=[],
        help="also time the step functions saved in this folder (may be repeated)",
    )
    ap.add_argument("--rounds", type=int, default=ROUNDS, help="interleaved rounds")
    ap.add_argument(
        "--cpu",
        action="store_true",
        help="time this process's CPU time, not wall time (steadier on a loaded machine)",
    )
    args = ap.parse_args()
    t_all = time.perf_counter()

    rt, t_load = load(grl_text(), "<bench 1000 plans>")
    sf = rt.step_function
    hw, lean = HandWritten(), Lean()
    regs = slots_of(rt, workload1_registers(rt))
    st, (hst, lst), _ = check_same(rt, [hw, lean], regs, WARM)
    *_, counts = check_same(rt, [hw, lean], regs, WARM + CYCLES)
    lines = len(sf.source.splitlines())
    print(
        f"workload 1: {N} plans and {N} actions: {len(sf.slots)} state slots, {lines} "
        f"generated lines; loaded in {t_load:.1f} s; counts, triggers and arguments "
        f"agree over {WARM + CYCLES} cycles ({counts} loop iterations done in all)"
    )
    rt2, t_load2 = load(counter_text(), "<bench 1000 counters>")
    sf2 = rt2.step_function
    lean2 = LeanCounter()
    regs2 = slots_of(rt2, workload2_registers(rt2))
    st2, (lst2,), _ = check_same(rt2, [lean2], regs2, WARM)
    *_, counts2 = check_same(rt2, [lean2], regs2, WARM + CYCLES)
    print(
        f"workload 2: {N} plans: {len(sf2.slots)} state slots, "
        f"{len(sf2.source.splitlines())} generated lines; loaded in {t_load2:.1f} s; "
        f"counts agree over {WARM + CYCLES} cycles ({counts2} counted in all)"
    )
    rt3, t_load3 = load(napper_text(), "<bench 1000 nappers>")
    sf3 = rt3.step_function
    lean3 = LeanNapper()
    regs3 = slots_of(rt3, workload2_registers(rt3, "w", "z"))
    st3, (lst3,), _ = check_same(rt3, [lean3], regs3, PERIOD)  # timed from cycle PERIOD
    *_, counts3 = check_same(rt3, [lean3], regs3, 2 * PERIOD + CYCLES)
    print(
        f"workload 3: {N} plans: {len(sf3.slots)} state slots, "
        f"{len(sf3.source.splitlines())} generated lines; loaded in {t_load3:.1f} s; "
        f"counts agree over {2 * PERIOD + CYCLES} cycles ({counts3} counted in all)"
    )
    rt.step(WARM)
    if args.save:
        Path(args.save).mkdir(parents=True, exist_ok=True)
        for w, (f, s) in {"1": (sf, st), "2": (sf2, st2), "3": (sf3, st3)}.items():
            (Path(args.save) / f"workload{w}.py").write_text(f.source)
            (Path(args.save) / f"workload{w}.state").write_bytes(pickle.dumps(s))
    runs = {
        "1 (a) generated": generated_run(sf.fn, [], st),
        "1 (a) rt.step()": step_run(rt, st),
        "1 (b) hand-written": hand_run(hw, hst),
        "1 (c) lean": hand_run(lean, lst),
        "2 (a) generated": generated_run(sf2.fn, [], st2),
        "2 (c) lean": hand_run(lean2, lst2),
        "3 (a) generated": generated_run(sf3.fn, [], st3, PERIOD),
        "3 (c) lean": hand_run(lean3, lst3, PERIOD),
    }
    timed = {"1": (sf.fn, st, WARM), "2": (sf2.fn, st2, WARM), "3": (sf3.fn, st3, PERIOD)}
    for w, (f, s, warm) in timed.items():
        for d in args.against:
            runs[f"{w} (a') {Path(d).name}"] = saved(d, f"workload{w}", f, s, warm)
    us = interleaved(runs, args.rounds, time.process_time if args.cpu else time.perf_counter)
    for name, v in us.items():
        print(f"{name:32} {v:8.1f} us/cycle")
    print(f"workload 1: a/b = {us['1 (a) generated'] / us['1 (b) hand-written']:.2f} (<= 1.5)")
    print(f"workload 1: a/c = {us['1 (a) generated'] / us['1 (c) lean']:.2f}")
    print(f"workload 2: a/c = {us['2 (a) generated'] / us['2 (c) lean']:.2f} (<= 1.0)")
    print(f"workload 3: a/c = {us['3 (a) generated'] / us['3 (c) lean']:.2f} (<= 0.2)")
    for w in "123":
        for d in args.against:
            a = us[f"{w} (a') {Path(d).name}"]
            print(f"workload {w}: {Path(d).name} a'/c = {a / us[f'{w} (c) lean']:.2f}")
    print(f"total {time.perf_counter() - t_all:.0f} s")


if __name__ == "__main__":
    main()
