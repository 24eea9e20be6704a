"""The history of a running program: the last cycles' inputs and committed state, from
which any value of any of them is computed again, exactly.

A cycle is a pure function of the state it starts from and that cycle's inputs, clocks
and step function, so a `Frame` keeps just those (the inputs and state as tuples: the
runtime writes its own lists in place between cycles, a host's start or a relink), and
`values(cycle)` runs that cycle's step function again on them. The step functions of
older program generations stay alive while a frame holds them. The frames are a deque
bounded by a number of cycles (`seconds` at the host's rate), so the memory is bounded.

`Runtime.rewind(k)` puts the program back to how it was k cycles ago; a host that can
put its world back too (the simulator: `Simulation.rewind`) does so for the same cycle.
"""

from __future__ import annotations

import math
import sys
from collections import deque
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from grl.compiler.generate import StepFunction
from grl.errors import GrlError
from grl.reader import Pair, Symbol, make_list, read_all, sym
from grl.signals.signal import Signal

from .elements import slot_of
from .values import root_value

if TYPE_CHECKING:
    from .runtime import Runtime
    from .whatif import WhatIf


class Frame(NamedTuple):
    """What cycle `cycle` started from: enough to run it again."""

    cycle: int
    time: float
    dt: float
    inputs: tuple[Any, ...]
    state: tuple[Any, ...]
    step: StepFunction
    generation: int


class History:
    """The last `cycles` cycles of a Runtime (`Runtime.keep_history`)."""

    def __init__(self, cycles: int, rt: Runtime) -> None:
        if cycles < 1:
            raise GrlError(f"a history keeps at least one cycle, not {cycles}")
        self.frames: deque[Frame] = deque(maxlen=cycles)
        self.rt = rt
        # the last cycle computed again: (cycle, its values, the state it committed)
        self._computed: tuple[int, tuple[Any, ...], list[Any]] | None = None

    @property
    def capacity(self) -> int:
        return self.frames.maxlen or 0

    def keep(self, frame: Frame) -> None:
        self.frames.append(frame)

    def span(self) -> tuple[int, int] | None:
        """(first, last) cycle kept, or None before the first cycle."""
        if not self.frames:
            return None
        return self.frames[0].cycle, self.frames[-1].cycle

    def describe_span(self) -> str:
        span = self.span()
        return "no cycle yet" if span is None else f"cycles {span[0]} to {span[1]}"

    def cycle_of(self, spec: int) -> int:
        """An absolute cycle number (0 or more), or -K: K cycles before the last."""
        span = self.span()
        if span is None:
            raise GrlError("the history is empty: no cycle has run since it was kept")
        cycle = span[1] + spec if spec < 0 else spec
        if not span[0] <= cycle <= span[1]:
            raise GrlError(f"cycle {cycle} is not in the history (it keeps {self.describe_span()})")
        return cycle

    def frame(self, cycle: int) -> Frame:
        cycle = self.cycle_of(cycle)
        return self.frames[cycle - self.frames[0].cycle]

    def values(self, cycle: int) -> tuple[Frame, tuple[Any, ...]]:
        """The frame of `cycle` and the values its step function computed, computed
        again (the last one asked is cached: ,why reads many of one cycle)."""
        f = self.frame(cycle)
        if self._computed is None or self._computed[0] != f.cycle:
            values, nxt = f.step.fn(list(f.inputs), list(f.state), f.time, f.dt, f.cycle)
            self._computed = (f.cycle, values, nxt)
        return f, self._computed[1]

    def committed(self, cycle: int) -> tuple[Frame, list[Any]]:
        """The frame of `cycle` and the state it committed (what the next one read)."""
        f, _ = self.values(cycle)
        assert self._computed is not None
        return f, self._computed[2]

    def value(self, cycle: int, name: str) -> object:
        """The value the named signal had at `cycle` (the program that ran then)."""
        f, values = self.values(cycle)
        if name in f.step.roots:
            return root_value(f.step.roots[name], values)
        clocks: dict[str, object] = {"time": f.time, "dt": f.dt, "cycle": f.cycle}
        if name in clocks:
            return clocks[name]
        raise GrlError(f"no signal named {name} at cycle {f.cycle}")

    def names(self, cycle: int) -> list[str]:
        return list(self.frame(cycle).step.roots)

    def state(self, cycle: int, register: object) -> object:
        """A register's value as cycle `cycle` committed it."""
        f, state = self.committed(cycle)
        return state[slot_of(f.step, register)]

    def plan_state(self, cycle: int, name: str) -> str | None:
        """Where the plan `name` was after cycle `cycle` (None: not a plan then)."""
        f, state = self.committed(cycle)

        def read(register: object) -> object:
            return state[slot_of(f.step, register)]

        for linked in f.step.network.machines:
            where = linked.describe(name, read)
            if where is not None:
                return where
        return None

    def at(self, cycle: int, expr: str) -> object:
        """The value of `expr` (a signal's name, or an expression over signals) at
        `cycle` (-K: K cycles before the last)."""
        return at(self, cycle, expr)

    def why(self, name: str, cycle: int | None = None) -> list[str]:
        """Why `name` had its value at `cycle` (default the last), as lines (why.py)."""
        from .why import why

        return why(self, name, cycle)

    def whatif(self, seconds: float | None = None) -> WhatIf:
        """The last `seconds` (default all) of recorded inputs through the running
        program, compared with what happened (whatif.py)."""
        from .whatif import whatif

        return whatif(self, seconds)

    def drop_after(self, cycle: int) -> None:
        """Forget the cycles from `cycle` on (a rewind: they did not happen)."""
        while self.frames and self.frames[-1].cycle >= cycle:
            self.frames.pop()
        self._computed = None

    def memory(self) -> int:
        """Bytes the frames hold, estimated from one frame (their values are shared
        with the program where they did not change, so this is an upper bound)."""
        if not self.frames:
            return 0
        f = self.frames[-1]
        one = sys.getsizeof(f) + sum(
            sys.getsizeof(part) + sum(_size(v) for v in part) for part in (f.inputs, f.state)
        )
        return one * len(self.frames)


def _size(v: object) -> int:
    nbytes = getattr(v, "nbytes", None)
    return sys.getsizeof(v) + (nbytes if isinstance(nbytes, int) else 0)


def cycles_for(seconds: float, dt: float, hz: float | None = None) -> int:
    """How many cycles `seconds` of history is, at the host's rate (or 1/dt)."""
    rate = hz if hz else 1.0 / dt
    if not (math.isfinite(seconds) and seconds > 0):
        raise GrlError(f"a history of {seconds} seconds: it must be a finite number above 0")
    return max(1, math.ceil(seconds * rate))


def at(history: History, cycle: int, text: str) -> object:
    """The value of the expression `text` at `cycle`: a signal's name, or an expression
    over the program's signals, evaluated with each signal it names bound to its value at
    that cycle (so `(< front 200)` is a boolean, not a signal)."""
    c = history.cycle_of(cycle)
    forms = read_all(text, "<at>")
    if len(forms) != 1:
        raise GrlError(f"one expression, not {len(forms)}: {text}")
    datum = forms[0]
    if isinstance(datum, Symbol):
        return history.value(c, datum.name)
    known = set(history.names(c)) | {"time", "dt", "cycle"}
    symbols = {s.name for s in _symbols(datum)}
    changing = sorted(n for n in symbols if n.startswith("define") or n.endswith("!"))
    if changing:  # a question about the past changes nothing now
        raise GrlError(
            f"{text} would change the program ({changing[0]}): ask with an expression that "
            "only reads"
        )
    with history.rt.lock:  # the values of that cycle; evaluating them needs no lock
        names = sorted(n for n in symbols if n in known)
        values = [_scheme(history.value(c, n)) for n in names]
    quote = sym("quote")
    bindings = make_list(make_list([sym(n), make_list([quote, v])]) for n, v in zip(names, values))
    value = history.rt.interp.eval_datum(make_list([sym("let"), bindings, datum]))
    if isinstance(value, Signal):
        raise GrlError(
            f"{text} is a signal at cycle {c}, not a value: it reads something the history "
            "does not hold (a signal without a name, a plan's state)"
        )
    return value


def _scheme(value: object) -> object:
    """A signal's value as Scheme code works on it (a vector as a Scheme vector)."""
    return value.tolist() if isinstance(value, np.ndarray) else value


def _symbols(datum: object) -> Iterator[Symbol]:
    while isinstance(datum, Pair):
        yield from _symbols(datum.car)
        datum = datum.cdr
    if isinstance(datum, Symbol):
        yield datum
