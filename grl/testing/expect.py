"""Temporal expectations, compiled into the test's network as signals with state.

    (expect (always C))   (expect (never C))   (expect (eventually C))
    (expect (at-least N C))   (expect (at-most N C))   (expect (exactly N C))
    (expect (after S E))      E checked from S seconds on
    (expect (within S E))     E checked in the S seconds from its start; a bare
                              condition under within means (eventually C)
    (expect C)                a bare condition means (always C)

C is any signal expression of the program that is true or false (it may read every
signal, `(running? plan)`, the simulator's `collisions`, `clearance` and pose, `time`).
Each expectation becomes one status signal, -1 failed, 0 open, 1 passed, which keeps
the first verdict it reaches (`previous` of itself): the runner reads it after each
cycle and interprets nothing. The window of an expectation is `from <= time <= until`
(times compared within 1e-9 s, so `(after 1.0 ...)` includes the cycle at 1.0 s); at the
last cycle of the run, or the first past its window, an open expectation is decided:
`always`, `never` and `at-most` pass, `eventually` and `at-least` fail, `exactly`
compares its count.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from grl import Runtime
from grl.errors import GrlError
from grl.reader import Pair, Span, Symbol, write_string

from .source import TestSource, elements, number, whole

QUANTIFIERS = ("always", "never", "eventually", "at-least", "at-most", "exactly")
WINDOWS = ("after", "within")
COUNTED = ("at-least", "at-most", "exactly")
EPS = 1e-9
PREFIX = "%expect"  # no user signal is named so: the reader's identifiers may, but the
# names below hold a number and a dash after it, e.g. %expect3-holds


@dataclass
class Expectation:
    """One `(expect ...)` of a test: its quantifier over a condition in a window."""

    index: int
    text: str  # the expect form as written
    span: Span  # of the expect form
    kind: str  # one of QUANTIFIERS
    condition: object  # the datum
    condition_span: Span
    start: float = 0.0  # seconds
    until: float = math.inf
    count: int = 0  # for the counted kinds
    reads: list[str] = field(default_factory=list)  # the program's signals it names

    @property
    def status(self) -> str:
        return f"{PREFIX}{self.index}"

    @property
    def holds(self) -> str:
        return f"{PREFIX}{self.index}-holds"

    @property
    def counter(self) -> str:
        return f"{PREFIX}{self.index}-count"


def _head(datum: object) -> str | None:
    if isinstance(datum, Pair) and isinstance(datum.car, Symbol):
        return datum.car.name
    return None


def parse(source: TestSource, index: int, form: object, span: Span) -> Expectation:
    """The expectation of `(expect E)` (located errors for a malformed one)."""
    parts = elements(form, span)
    if len(parts) != 2:
        raise GrlError(
            "expect takes one expectation: (expect (always C)), (expect (eventually C)), ...",
            span,
        )
    datum, where = parts[1]
    start, until = 0.0, math.inf
    kind = None
    while _head(datum) in WINDOWS:
        name = _head(datum)
        args = elements(datum, where)
        if len(args) != 3:
            raise GrlError(f"{name} takes seconds and an expectation: ({name} S E)", where)
        seconds = number(args[1][0], args[1][1], f"{name}'s seconds")
        if name == "after":
            start += seconds
        else:
            until = min(until, start + seconds)
        if start > until:
            raise GrlError(f"after {seconds} s starts past the end of its within window", where)
        datum, where = args[2]
        if name == "within" and _head(datum) not in (*QUANTIFIERS, *WINDOWS):
            kind = "eventually"  # (within S C): C true at some cycle of the window
            break
    count = 0
    if kind is None and _head(datum) in QUANTIFIERS:
        kind = _head(datum)
        args = elements(datum, where)
        want = 3 if kind in COUNTED else 2
        if len(args) != want:
            shape = f"({kind} N C)" if kind in COUNTED else f"({kind} C)"
            raise GrlError(f"{kind} takes {want - 1} argument(s): {shape}", where)
        if kind in COUNTED:
            count = whole(*args[1], f"{kind}'s count")
        datum, where = args[-1]
    kind = kind or "always"
    _no_temporal_inside(datum, where)
    return Expectation(index, source.excerpt(span), span, kind, datum, where, start, until, count)


def _no_temporal_inside(datum: object, span: Span) -> None:
    """A temporal form inside a condition is a mistake this module can name."""
    if not isinstance(datum, Pair):
        return
    head = _head(datum)
    if head in QUANTIFIERS or head in WINDOWS:
        raise GrlError(
            f"({head} ...) is an expectation, not a signal: it cannot stand inside a "
            "condition (write one expect for each)",
            span,
        )
    for element, where in elements(datum, span)[1:]:
        _no_temporal_inside(element, where)


def names_in(datum: object) -> list[str]:
    """Every symbol in `datum`, in order, once."""
    out: list[str] = []

    def walk(x: object) -> None:
        while isinstance(x, Pair):
            walk(x.car)
            x = x.cdr
        if isinstance(x, Symbol) and x.name not in out:
            out.append(x.name)

    walk(datum)
    return out


def compile_all(
    rt: Runtime, source: TestSource, expectations: list[Expectation], last_cycle: int
) -> None:
    """Add each expectation's signals to `rt`'s network: its condition, evaluated where
    it stands in the test file, then (one transaction for all) its status."""
    for e in expectations:
        value = source.eval(rt, e.condition_span)
        rt.define(f"{e.holds}-value", value)
    rt.eval(
        "\n".join(f"(define-signal {e.holds} {e.holds}-value)" for e in expectations),
        "<grl test expectations>",
    )
    for e in expectations:
        d = rt.definition(e.holds)
        if d is not None and d.type != "bool":
            kind = d.type if d.shape == () else f"vector of {d.shape[0]}"
            raise GrlError(
                f"expect: {write_string(e.condition)} is a {kind} signal, not a condition "
                "(true or false): compare it, e.g. (> x 0)",
                e.condition_span,
            )
    rt.eval("\n".join(_status(e, last_cycle) for e in expectations), "<grl test expectations>")
    known = set(rt.names()) | {"time", "cycle", "dt"}
    for e in expectations:
        e.reads = [n for n in names_in(e.condition) if n in known]


def _status(e: Expectation, last_cycle: int) -> str:
    """The GRL source of the expectation's status signal (and its counter)."""
    inside = [f"(>= time {e.start - EPS!r})"]
    if math.isfinite(e.until):
        inside.append(f"(<= time {e.until + EPS!r})")
        closed = f"(or (> time {e.until + EPS!r}) (>= cycle {last_cycle}))"
    else:
        closed = f"(>= cycle {last_cycle})"
    active = f"(and {' '.join(inside)} {e.holds})"
    negated = f"(and {' '.join(inside)} (not {e.holds}))"
    lines = []
    if e.kind in COUNTED:
        lines += [
            f"(define-signal {e.counter})",
            f"(define-signal {e.counter} (+ (previous {e.counter} 0) (if {active} 1 0)))",
        ]
    n, c = e.count, e.counter
    # each kind's arms: (the test, the status it gives: -1 failed, 1 passed, or code)
    by_kind: dict[str, list[tuple[str, int | str]]] = {
        "always": [(negated, -1), (closed, 1)],
        "never": [(active, -1), (closed, 1)],
        "eventually": [(active, 1), (closed, -1)],
        "at-least": [(f"(>= {c} {n})", 1), (closed, -1)],
        "at-most": [(f"(> {c} {n})", -1), (closed, 1)],
        "exactly": [(f"(> {c} {n})", -1), (closed, f"(if (= {c} {n}) 1 -1)")],
    }
    rules = by_kind[e.kind]
    arms = " ".join(f"({test} {value})" for test, value in rules)
    s = e.status
    lines += [
        f"(define-signal {s})",
        f"(define-signal {s} (let ((was (previous {s} 0))) "
        f"(cond ((not (= was 0)) was) {arms} (else 0))))",
    ]
    return "\n".join(lines)


def explain(e: Expectation, passed: bool, time: float, end: float, count: int | None) -> str:
    """Why the expectation was decided as it was, in one clause."""
    window = _window(e, end)
    if e.kind == "always":
        return f"it was false at {_s(time)}" if not passed else f"it held {window}"
    if e.kind == "never":
        return f"it was true at {_s(time)}" if not passed else f"it never held {window}"
    if e.kind == "eventually":
        return f"it held at {_s(time)}" if passed else f"it was never true {window}"
    cycles = "cycle" if count == 1 else "cycles"
    held = f"it was true in {count} {cycles} {window}"
    if e.kind == "at-least":
        return f"{held}, fewer than {e.count}" if not passed else f"{held}"
    if e.kind == "at-most":
        return f"{held}, more than {e.count}" if not passed else held
    return held + ("" if passed else f", not {e.count}")


def _window(e: Expectation, end: float) -> str:
    until = min(e.until, end)
    return f"from {_s(e.start)} to {_s(until)}"


def _s(t: float) -> str:
    return f"{round(t, 6)!r} s"
