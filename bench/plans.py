"""Benchmark of 1000 plans running at once, against the same FSMs hand-written in Python.

Run: python bench/plans.py (about 20 s). Each plan i calls its own action, sleeps and
counts, for ever:

    (define-register n_i 0)
    (define-action (a_i (until 0)) (terminate-when (>= cycle until)) (* until 2))
    (define-plan (p_i)
      (while (< n_i 1000000)
        (a_i (+ cycle k_i))          ; k_i = 1 + i mod 5: the action runs k_i cycles
        (sleep ms_i)                 ; ms_i = 10 * (1 + i mod 7)
        (set! n_i (+ n_i 1))))
    (start (p_i))

so the plans drift apart and every state of the FSM is being executed by some plan in
every cycle. Timed in this process, threading each one's own state from cycle to cycle:

  (a) the generated step function (`rt.step_function.fn`) called directly, and
      `rt.step()` to show the runtime's own overhead per cycle;
  (b) the anchor: the same 1000 FSMs and actions hand-written in Python as a person
      would (one loop over the plans, the state in lists, one `if`/`elif` per state),
      with the same semantics: every read sees the committed state (SPEC §7), every
      write goes to the next state, an action's self-update first and its plan's
      writes after; it returns the same values (each n_i, each action's activation
      and motor vector, each plan's running flag).

Both give the same n_i, triggers and arguments for 400 cycles (checked below).
Target (DESIGN.md): a/b <= 1.5.
"""

from __future__ import annotations

import gc
import math
import time

from grl import Runtime

N = 1000
DT = 0.01
WARM = 100  # cycles run before timing, so the plans have drifted apart
CYCLES = 300  # per timed run
REPEAT = 5  # timed runs; the best is reported
LIMIT = 1_000_000


def k_of(i: int) -> int:
    return 1 + i % 5


def ms_of(i: int) -> int:
    return 10 * (1 + i % 7)


def grl_text() -> str:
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


# --- measuring -------------------------------------------------------------------------


def per_cycle_us(run_cycles) -> float:
    """Best of REPEAT runs of CYCLES cycles, in microseconds per cycle."""
    best = math.inf
    for _ in range(REPEAT):
        gc.collect()
        t = time.perf_counter()
        run_cycles(CYCLES)
        best = min(best, time.perf_counter() - t)
    return best / CYCLES * 1e6


def generated_loop(fn, inp, st0):
    def run(n: int) -> None:
        st = st0
        for c in range(WARM, WARM + n):
            st = fn(inp, st, c * DT, DT, c)[1]

    return run


def hand_loop(hw: HandWritten, st0):
    def run(n: int) -> None:
        st = st0
        for c in range(WARM, WARM + n):
            st = hw.step(st, c * DT, c)[1]

    return run


def check_same(rt: Runtime, hw: HandWritten, cycles: int) -> tuple:
    """Run both `cycles` cycles from the start; compare every count, trigger and
    argument in every cycle. Returns the generated and hand-written states after,
    and the number of loop iterations done."""
    sf = rt.step_function

    def key_of(sig) -> int:
        node = sf.network.node_of(sig)
        return next(j for j, s in enumerate(sf.slots) if s.key[0] == node.key)

    cells = rt.table.cells
    regs = []
    for i in range(N):
        a = cells[f"a{i}"].definition.action
        regs.append(
            (
                key_of(cells[f"n{i}"].definition),
                key_of(a.trigger),
                key_of(a.args["until"]),
                key_of(cells[f"p{i}"].definition.trigger),
            )
        )
    st = [s.init for s in sf.slots]
    for *_, jp in regs:  # what the top-level (start (p_i)) does before cycle 0
        st[jp] = True
    hst = hw.initial()
    for c in range(cycles):
        _, st = sf.fn([], st, c * DT, DT, c)
        _, hst = hw.step(hst, c * DT, c)
        for i, (jn, jt, ju, jp) in enumerate(regs):
            got = (st[jn], st[jt], st[ju], st[jp])
            want = (hst[0][i], hst[1][i], hst[2][i], hst[3][i])
            if got != want:
                raise AssertionError(f"cycle {c}, plan {i}: generated {got}, hand {want}")
    return st, hst, sum(st[jn] for jn, *_ in regs)


def main() -> None:
    t_all = time.perf_counter()
    text = grl_text()
    rt = Runtime(dt=DT)
    t = time.perf_counter()
    rt.eval(text, "<bench 1000 plans>")
    t_load = time.perf_counter() - t
    sf = rt.step_function
    hw = HandWritten()
    st, hst, _ = check_same(rt, hw, WARM)
    *_, counts = check_same(rt, hw, WARM + CYCLES)
    lines = len(sf.source.splitlines())
    print(
        f"{N} plans and {N} actions: {len(sf.slots)} state slots, {lines} generated "
        f"lines; loaded in {t_load:.1f} s"
    )
    print(
        f"correctness: counts, triggers and arguments agree over {WARM + CYCLES} cycles "
        f"({counts} loop iterations done in all)"
    )

    t_a = per_cycle_us(generated_loop(sf.fn, [], st))
    rt.step(WARM)
    t_step = per_cycle_us(rt.step)
    t_b = per_cycle_us(hand_loop(hw, hst))
    print(f"{'(a) generated step function':36} {t_a:8.1f} us/cycle")
    print(f"{'(a) rt.step()':36} {t_step:8.1f} us/cycle  (runtime overhead {t_step - t_a:+.1f} us)")
    print(f"{'(b) hand-written FSMs':36} {t_b:8.1f} us/cycle")
    print(f"a/b = {t_a / t_b:.2f}  (target <= 1.5)")
    diagnose(sf, st)
    print(f"total {time.perf_counter() - t_all:.0f} s")


def diagnose(sf, st) -> None:
    """Where the generated time goes: the step function cut after its signals (every
    register loaded, every signal the plans read computed, the next-state list), and
    after the actions' self-updates; the rest is the plans' states and the return."""
    lines = sf.source.splitlines()
    nx = next(i for i, line in enumerate(lines) if line.startswith("    __nx = "))
    plans = next(i for i, line in enumerate(lines) if line.startswith("    # plan ")) - 1
    for label, cut in (
        ("signals and next-state list", nx + 1),
        ("  + the actions' self-updates", plans),
    ):
        ns = dict(sf.fn.__globals__)
        src = "\n".join(lines[:cut] + ["    return (), __nx"]) + "\n"
        exec(compile(src, "<cut>", "exec"), ns)
        t = per_cycle_us(generated_loop(ns["__grl_step"], [], st))
        print(f"{'  (a) ' + label:36} {t:8.1f} us/cycle")


if __name__ == "__main__":
    main()
