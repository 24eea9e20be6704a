"""The forms of a test file: what the runner reads from it, before anything runs.

    (load "wall-follow.grl")                 ; the program, found beside the test file
    (define-test "name" clause ...)          ; one test

Every top-level form that is not a `define-test` is the test file's prelude, evaluated in
each test's fresh Runtime in order (a top-level `load` names a file beside the test
file). A test's clauses (docs/testing.md):

    (world NAME-OR-FILE) (sonar ray|sector)     the simulator fixture, and its noise:
    (noise) (noise (sonar MM) (odometry F))     grl sim's --noise; (seed N) its --seed
    (inputs (NAME EXPR) ...)      scripted inputs' values from the start
    (inputs-from "run.mcap")      a recording's inputs, cycle by cycle (.mcap or .csv)
    (at S action ...)             at S seconds: (set-input! NAME [INDEX] EXPR), or any
                                  GRL form (a redefinition, a start or stop of a plan)
    (ramp NAME [INDEX] FROM TO S0 S1)   an input going linearly from FROM at S0 to TO at S1
    (seconds S) (cycles N) (dt S) how long, and the step (default 0.05 s, as grl sim)
    (expect E)                    a temporal expectation (grl/testing/expect.py)

Any other form in a test is evaluated before its run, in order: a redefinition of a
signal, action or plan, a `(start (plan))`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from grl.errors import GrlError
from grl.reader import MString, Pair, Span, Symbol, write_string

from . import expect
from .source import TestSource, elements, named_pairs, number, whole

DT = 0.05  # the step of a test, as grl sim's (grl.cli.DT)


@dataclass
class Event:
    """What a test does at a time: set an input (whole, or one element), or evaluate a
    form (span)."""

    time: float
    span: Span
    input: str | None = None
    index: int | None = None
    value: Span | None = None  # the expression of the input's value


@dataclass
class Ramp:
    input: str
    index: int | None
    start_value: float
    end_value: float
    start: float
    end: float
    span: Span


@dataclass
class TestSpec:
    """One `define-test`, as written."""

    name: str
    span: Span
    setup: list[Span] = field(default_factory=list)
    world: str | None = None
    world_span: Span | None = None
    sonar: str = "ray"
    noise: str | None = None  # the model as grl sim's --noise gives it ("" the default)
    noise_span: Span | None = None
    seed: int | None = None
    seconds: float | None = None
    cycles: int | None = None
    dt: float | None = None  # None: the recording's, else DT
    inputs: list[tuple[str, Span]] = field(default_factory=list)
    recording: str | None = None
    recording_span: Span | None = None
    events: list[Event] = field(default_factory=list)
    ramps: list[Ramp] = field(default_factory=list)
    expectations: list[expect.Expectation] = field(default_factory=list)

    @property
    def where(self) -> str:
        return f"{self.span.source}:{self.span.line}"


@dataclass
class TestFile:
    """A test file: its source, prelude (spans of the forms every test evaluates first;
    a `load` is ("load", path, span)) and tests."""

    source: TestSource
    prelude: list[tuple[str, str | None, Span]]
    tests: list[TestSpec]


def read_test_file(path: str) -> TestFile:
    """Read and check the forms of a test file (a located GrlError if one is wrong)."""
    return parse_test_file(TestSource.read(path))


def parse_test_file(source: TestSource) -> TestFile:
    """The forms of a test file's text, checked."""
    prelude: list[tuple[str, str | None, Span]] = []
    tests: list[TestSpec] = []
    seen: dict[str, Span] = {}
    for datum, span in source.forms():
        head = datum.car.name if isinstance(datum, Pair) and isinstance(datum.car, Symbol) else ""
        if head == "define-test":
            test = _test(source, datum, span)
            if test.name in seen:
                raise GrlError(
                    f"a second test named {test.name!r} (the first is at {seen[test.name]})",
                    span,
                )
            seen[test.name] = span
            tests.append(test)
        elif head == "load":
            args = elements(datum, span)
            if len(args) != 2 or not isinstance(args[1][0], MString):
                raise GrlError('load takes one file name: (load "program.grl")', span)
            prelude.append(("load", source.resolve(args[1][0].s), span))
        elif tests:
            raise GrlError(
                "the prelude of a test file (its load and definitions) comes before its "
                "first define-test; put definitions for one test inside it",
                span,
            )
        else:
            prelude.append(("form", None, span))
    return TestFile(source, prelude, tests)


CLAUSES = (
    "world",
    "sonar",
    "noise",
    "seed",
    "inputs",
    "inputs-from",
    "at",
    "ramp",
    "seconds",
    "cycles",
    "dt",
    "expect",
)


def _test(source: TestSource, form: object, span: Span) -> TestSpec:
    parts = elements(form, span)
    if len(parts) < 2 or not isinstance(parts[1][0], MString):
        raise GrlError('define-test takes a name, then clauses: (define-test "name" ...)', span)
    test = TestSpec(parts[1][0].s, span)
    for clause, where in parts[2:]:
        head = _head(clause)
        if head not in CLAUSES:
            test.setup.append(where)  # a redefinition, a (start (p)): evaluated first
            continue
        _clause(source, test, clause, elements(clause, where), where)
    if test.seconds is not None and test.cycles is not None:
        raise GrlError("a test gives (seconds S) or (cycles N), not both", span)
    if test.seconds is None and test.cycles is None and test.recording is None:
        raise GrlError(
            f"test {test.name!r} does not say how long it runs: add (seconds S) or (cycles N)",
            span,
        )
    if test.world is not None and (test.inputs or test.recording):
        raise GrlError(
            "a test runs in a world or on scripted inputs, not both: the simulator "
            "supplies the sensors",
            span,
        )
    if not test.expectations:
        raise GrlError(f"test {test.name!r} expects nothing: add (expect ...)", span)
    return test


def _head(datum: object) -> str:
    if isinstance(datum, Pair) and isinstance(datum.car, Symbol):
        return datum.car.name
    return ""


def _clause(
    source: TestSource, test: TestSpec, clause: object, args: list[tuple[object, Span]], where: Span
) -> None:
    head = _head(clause)

    def one(what: str) -> tuple[object, Span]:
        if len(args) != 2:
            raise GrlError(f"{head} takes one {what}: ({head} {what.upper()})", where)
        return args[1]

    if head == "world":
        value, at = one("name")
        test.world_span = where
        if isinstance(value, Symbol):
            test.world = value.name
        elif isinstance(value, MString):
            test.world = source.resolve(value.s)
        else:
            raise GrlError(f"world takes a name or a file, not {write_string(value)}", at)
    elif head == "sonar":
        value, at = one("model")
        if not isinstance(value, Symbol) or value.name not in ("ray", "sector"):
            raise GrlError(f"sonar is ray or sector, not {write_string(value)}", at)
        test.sonar = value.name
    elif head == "noise":  # (noise) the default model, (noise (sonar 30) (odometry 0.05))
        message = "noise takes (sonar MM) and (odometry FRACTION), or nothing"
        pairs = named_pairs(args[1:], message)
        test.noise = ",".join(f"{name}={write_string(value)}" for name, value, _ in pairs)
        test.noise_span = where
    elif head == "seed":
        test.seed = whole(*one("number"), "seed")
    elif head == "seconds":
        test.seconds = number(*one("seconds"), "seconds")
    elif head == "cycles":
        test.cycles = whole(*one("count"), "cycles", 1)
    elif head == "dt":
        test.dt = number(*one("seconds"), "dt")
        if test.dt == 0:
            raise GrlError("dt must be above 0", where)
    elif head == "inputs":
        message = "inputs takes (NAME EXPR) pairs: (inputs (sonar 3000.0))"
        test.inputs += [(name, at) for name, _, at in named_pairs(args[1:], message)]
    elif head == "inputs-from":
        value, at = one("file")
        if not isinstance(value, MString):
            raise GrlError('inputs-from takes a file name: (inputs-from "run.mcap")', at)
        test.recording = source.resolve(value.s)
        test.recording_span = where
    elif head == "at":
        if len(args) < 3:
            raise GrlError("at takes seconds and what happens then: (at S (set-input! x 1))", where)
        t = number(*args[1], "at's seconds")
        for action, at in args[2:]:
            test.events.append(_event(t, action, at))
    elif head == "ramp":
        test.ramps.append(_ramp(args, where))
    else:  # expect
        test.expectations.append(expect.parse(source, len(test.expectations) + 1, clause, where))


def _event(t: float, action: object, at: Span) -> Event:
    if _head(action) != "set-input!":
        return Event(t, at)  # any GRL form, evaluated at that time
    parts = elements(action, at)
    if len(parts) not in (3, 4) or not isinstance(parts[1][0], Symbol):
        raise GrlError("set-input! takes a name, an optional index and a value", at)
    index = None
    if len(parts) == 4:
        index = whole(*parts[2], "an index")
    return Event(t, at, parts[1][0].name, index, parts[-1][1])


def _ramp(args: list[tuple[object, Span]], where: Span) -> Ramp:
    shape = "(ramp NAME [INDEX] FROM TO START END)"
    if len(args) not in (6, 7) or not isinstance(args[1][0], Symbol):
        raise GrlError(f"ramp takes {shape}", where)
    index = whole(*args[2], "an index") if len(args) == 7 else None
    a, b, s0, s1 = args[-4:]
    lo, hi = number(*s0, "ramp's start"), number(*s1, "ramp's end")
    if hi <= lo:
        raise GrlError("a ramp's end must come after its start", s1[1])
    return Ramp(args[1][0].name, index, value_of(*a), value_of(*b), lo, hi, where)


def value_of(value: object, at: Span) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value):
        raise GrlError(f"a ramp goes between numbers, not {write_string(value)}", at)
    return float(value)
