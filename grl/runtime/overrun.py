"""Overruns: a real-time cycle that takes longer than its period, told with the signal
that cost most.

A host that runs the cycles in real time says at what rate (`Runtime.real_time(hz)`;
`Runtime.run(hz=...)` does it for its run). Each cycle is then timed, from its input
sources to its output callbacks: two clock readings, nothing else. The first cycle of a
program (until a load or eval defines something) and rate that takes longer than its
period is told once, `cycle 3 took 1140 ms at 20 Hz: most of it in bs`, to the `on_overrun`
callbacks (the REPL prints it above the prompt) or, with none, as a warning of the
logger `grl`; later ones are counted (`Runtime.overruns`).

Which signal cost most is found without slowing any other cycle: the overrun cycle's
computation is run once more, on the same committed state and inputs, under a line
tracer on the step function's code, whose lines map to signals as `grl show` names
them; its results are thrown away, nothing of it is committed. A cycle is a pure
function of its state and inputs unless it calls Scheme or the host (a lifted
procedure, a `vector-reduce` of a procedure, a plan's `(scheme ...)`, an operator a host
added with its own `compute`), whose side effects must not happen twice: such a
program's next cycle, which runs and commits as any other, is the one traced instead.
"""

from __future__ import annotations

import logging
import sys
import time
from collections.abc import Callable
from types import FrameType
from typing import TYPE_CHECKING, Any, NamedTuple

from grl.compiler.operators import OPERATORS, numpy_fold
from grl.compiler.step import StepFunction

if TYPE_CHECKING:
    from _typeshed import TraceFunction

    from .runtime import Runtime

log = logging.getLogger("grl")


class Overrun(NamedTuple):
    """One cycle that took longer than its period."""

    cycle: int
    seconds: float  # how long it took, from its input sources to its output callbacks
    hz: float  # the rate it was run at
    culprit: str | None = None  # the signal (or plan state) whose lines took longest
    share: float = 0.0  # the culprit's part of the step function's time
    elsewhere: float | None = None  # the signals' time, when it is within the period
    next_cycle: bool = False  # measured in the next cycle (the program calls Scheme)
    on_python: bool = False  # the culprit by the Python step function's lines (backend="c")

    def __str__(self) -> str:
        text = f"cycle {self.cycle} took {_ms(self.seconds)} ms at {self.hz:g} Hz"
        if self.elsewhere is not None:
            again = _ms(self.elsewhere)
            what = "the next cycle's signals" if self.next_cycle else "its signals, computed again,"
            return (
                f"{text}, but {what} took {again} ms, within the period: the time went "
                "elsewhere (the host's input sources or output callbacks, the garbage "
                "collector, another thread or process)"
            )
        if self.culprit is None:
            return text
        where = " (measured in the next cycle)" if self.next_cycle else ""
        if self.on_python:  # native code has no lines to time: its Python twin's do
            where = " (timed on the Python back end)"
        if self.share >= 0.5:
            return f"{text}: most of it in {self.culprit}{where}"
        return (
            f"{text}: no one signal took most of it; the costliest is {self.culprit} "
            f"({self.share:.0%}){where}"
        )


def _ms(seconds: float) -> str:
    ms = 1000 * seconds
    return f"{ms:.0f}" if ms >= 10 else f"{ms:.1f}"


class Overruns:
    """What a Runtime's real-time cycles overran: how many, the last, the last told."""

    def __init__(self) -> None:
        self.count = 0
        self.last: Overrun | None = None
        self.told: Overrun | None = None
        self.told_for: tuple[Any, ...] | None = None  # (program, hz) of the last one told
        self.program = 0  # counts the changes of the program (a load or eval that defines)

    def new_program(self) -> None:
        """The program changed (a load or eval defined or redefined something): its first
        overrun is told again. (An eval that defines nothing, `(+ 1 2)` at the prompt,
        relinks but is the same program.)"""
        self.program += 1


class Pace:
    """A Runtime's cycle at `hz` in real time: timed, and an overrun told (see above)."""

    def __init__(self, rt: Runtime, hz: float) -> None:
        self.rt = rt
        self.hz = hz
        self.period = 1.0 / hz
        self.pending: tuple[Overrun, int] | None = None  # to measure next cycle, program

    def __call__(self, t: float, dt: float) -> None:
        rt = self.rt
        if self.pending is not None:
            self._measure_next(t, dt)
            return
        step, state = rt._step, rt._state_vec
        started = time.perf_counter()
        rt._run_cycle(t, dt)
        took = time.perf_counter() - started
        if took > self.period:
            self._overran(step, state, t, dt, took)

    def _overran(
        self, step: StepFunction, state: list[Any], t: float, dt: float, took: float
    ) -> None:
        rt = self.rt
        o = Overrun(rt.cycle - 1, took, self.hz)
        record = rt.overruns
        record.count += 1
        record.last = o
        if record.told_for == (record.program, self.hz):
            return
        record.told_for = (record.program, self.hz)
        if not pure(step):
            self.pending = (o, record.program)
            return
        inputs = list(rt._input_vec)
        costs: dict[int, float] | None
        try:
            native = getattr(step.fn, "native", None)
            if native is None:
                costs = line_costs(step, lambda: step.fn(inputs, state, t, dt, o.cycle))
            else:
                o, costs = native_costs(o, step, native.python, inputs, state, t, dt)
        except Exception:  # the cycle ran; its second run only explains it
            costs = None
        tell(rt, explained(o, step, costs))

    def close(self) -> None:
        """The host stops running at this rate: an overrun still to be measured is told
        as it is."""
        if self.pending is not None:
            tell(self.rt, self.pending[0])
            self.pending = None

    def _measure_next(self, t: float, dt: float) -> None:
        rt = self.rt
        if self.pending is None:
            return
        o, program = self.pending
        self.pending = None
        step = rt._step
        if rt.overruns.program != program:  # a new program: not the one that overran
            tell(rt, o)
            self(t, dt)
            return
        costs: dict[int, float] = {}
        try:
            line_costs(step, lambda: rt._run_cycle(t, dt), costs)
        finally:
            tell(rt, explained(o, step, costs, next_cycle=True))


def tell(rt: Runtime, o: Overrun) -> None:
    """Tell the host of the overrun `o`: its on_overrun callbacks, else the log."""
    record = rt.overruns
    record.told = o
    if record.last is not None and record.last.cycle == o.cycle:
        record.last = o  # the same overrun, now explained
    if not rt.overrun_callbacks:
        log.warning("%s", o)
        return
    log.info("%s", o)
    for callback in rt.overrun_callbacks:
        try:
            callback(o)
        except Exception as e:  # telling must not stop the program
            log.warning("the on_overrun callback %r raised %s: %s", callback, type(e).__name__, e)


def pure(step: StepFunction) -> bool:
    """Whether the step function calls no Scheme or host procedure, so that running it
    again has no effect beyond its result (the primitives are pure; an operator a host
    added with its own `compute` is the host's code)."""
    for n in step.network.nodes:
        if n.op == "call" or (n.op == "vector-reduce" and numpy_fold(n.fn) is None):
            return False
        entry = OPERATORS.get(n.op)
        if entry is not None and entry.compute is not None:
            return False
    return not any(name.startswith("__thunk") for name in step.fn.__globals__)


def line_costs(
    step: StepFunction, call: Callable[[], object], costs: dict[int, float] | None = None
) -> dict[int, float]:
    """Run `call()` under a line tracer on the step function's code: the seconds spent on
    each line of its source (the time of whatever a line calls included, the tracer's
    own left out as far as it can be). Other frames are not traced, only entered."""
    costs = {} if costs is None else costs
    codes = step.codes
    clock = time.perf_counter
    at: list[Any] = [None, 0.0]  # the source line being timed, and since when
    callers: list[Any] = []  # the lines of the step function's frames that called a group

    def charge(now: float) -> None:
        if at[0] is not None:
            costs[at[0]] = costs.get(at[0], 0.0) + now - at[1]

    # an exception in a tracer would be raised in the traced frame, which may be a real
    # cycle (the next one's measure): none must get out of these two
    def line(frame: FrameType, event: str, arg: Any) -> TraceFunction:
        try:
            charge(clock())
            if event == "line" and frame.f_lineno is not None:
                at[0] = step.source_line(frame.f_code, frame.f_lineno)
            elif event == "return":
                at[0] = callers.pop() if callers else None
        except Exception:  # a line left unmeasured at worst
            pass
        at[1] = clock()
        return line

    def enter(frame: FrameType, event: str, arg: Any) -> TraceFunction | None:
        if frame.f_code not in codes:
            return None
        try:
            charge(clock())
            callers.append(at[0])
        except Exception:  # as above
            pass
        at[0] = None
        at[1] = clock()
        return line

    before = sys.gettrace()
    sys.settrace(enter)
    try:
        call()
    finally:
        sys.settrace(before)
    return costs


def native_costs(
    o: Overrun,
    step: StepFunction,
    python: Callable[..., object],
    inputs: list[Any],
    state: Any,
    t: float,
    dt: float,
) -> tuple[Overrun, dict[int, float] | None]:
    """An overrun of a native cycle (backend="c"): its C run again, timed whole (within
    the period: the time went elsewhere); else the lines of its Python step function
    (`python`, the same program) timed on the same state and inputs, for the signal that
    costs most (native code has no lines to time)."""
    started = time.perf_counter()
    step.fn(inputs, state, t, dt, o.cycle)
    again = time.perf_counter() - started
    if again <= 1.0 / o.hz:
        return o._replace(elsewhere=again), None
    own = list(state)  # the Python step function's state: a list of Python values
    costs = line_costs(step, lambda: python(inputs, own, t, dt, o.cycle))
    return o._replace(on_python=True), costs


def explained(
    o: Overrun, step: StepFunction, costs: dict[int, float] | None, next_cycle: bool = False
) -> Overrun:
    """`o` with the signal whose lines took longest in `costs` (None: not measured)."""
    if not costs:
        return o
    total = sum(costs.values())
    # the signals alone fit the period: the cycle's time was the host's, the collector's,
    # a first cycle's (the memory a new program touches); on Python it was the C's
    if total <= 1.0 / o.hz and not o.on_python:
        return o._replace(elsewhere=total, next_cycle=next_cycle)
    named = line_signals(step)
    per: dict[str, float] = {}
    for lineno, seconds in costs.items():
        name = named.get(lineno)
        if name is not None:
            per[name] = per.get(name, 0.0) + seconds
    if not per:
        return o
    culprit = max(per, key=per.__getitem__)
    return o._replace(culprit=culprit, share=per[culprit] / total, next_cycle=next_cycle)


def line_signals(step: StepFunction) -> dict[int, str]:
    """Each line of the step function's source that computes something → what it
    computes, in the user's words: the named signal (a sub-expression's line is its
    signal's, as `grl show` shows it), else what the line's node says (a plan's state:
    `patrol: sleeping (line 12)`)."""
    out: dict[int, str] = {}
    for name, lines in step.signal_lines.items():
        if name in step.roots:
            for lineno in lines:
                out.setdefault(lineno, name)
    for lineno, node in step.line_nodes.items():
        if lineno not in out and node.label:
            out[lineno] = node.label
    return out
