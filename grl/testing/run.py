"""Running one test: a fresh Runtime, the test file's prelude, the test's own forms, its
fixture (a simulated world, or scripted inputs), its expectations compiled into the
network, then the cycles, reading each expectation's status after each one.

Deterministic: a run depends only on the test file, the program it loads and the seed;
the same test gives the same trace every time, in any process.
"""

from __future__ import annotations

import contextlib
import logging
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field

from grl import Runtime
from grl.errors import FallbackWarning, GrlError
from grl.reader import write_string

from . import expect
from .fixtures import Fixture, make_fixture, recording_dt
from .forms import DT, TestFile, TestSpec


@dataclass
class Outcome:
    """How one expectation was decided: at which cycle, and what it read then (plain
    data, so a result crosses from a worker process)."""

    index: int  # the expectation's ordinal in its test, from 1
    text: str  # the expect form as written
    where: str  # file:line:col of the expect form
    passed: bool
    cycle: int
    time: float
    why: str
    values: list[tuple[str, str]] = field(default_factory=list)  # (name, value written)
    pose: tuple[float, float] | None = None  # the robot's, in a world


@dataclass
class Result:
    """What a test's run gave."""

    name: str
    file: str
    line: int
    passed: bool
    cycles: int = 0
    seconds: float = 0.0
    outcomes: list[Outcome] = field(default_factory=list)
    error: str | None = None  # a test that could not run, or a cycle that failed
    seed: int | None = None
    summary: list[str] = field(default_factory=list)  # the simulator's, in a world
    trace: list[tuple] = field(default_factory=list)  # (cycle, time, statuses...)
    plot: str | None = None  # "picture: PATH" of a failure's (--plots), or why none
    wall: float = 0.0  # seconds it took (JUnit's time)

    @property
    def failures(self) -> list[Outcome]:
        return [o for o in self.outcomes if not o.passed]


@dataclass
class Options:
    """What the runner was asked for, beyond the test itself."""

    seed: int = 0  # the seed of a test that names none
    plots: str | None = None  # a folder for the pictures of failing runs
    keep_trace: bool = True
    watch: tuple[str, ...] = ()  # signals to trace besides what expectations read ("*": all)
    backend: str = "python"  # "c": every test on the native step function (docs/testing.md)


def build(test_file: TestFile, test: TestSpec, options: Options) -> tuple[Runtime, Fixture]:
    """The test's Runtime, with its program, its own forms and its fixture, before its
    expectations are added."""
    dt = test.dt
    if dt is None and test.recording:
        try:
            dt = recording_dt(test.recording)
        except GrlError as e:
            e.located(test.recording_span)
            raise
    rt = Runtime(dt=dt or DT, backend=options.backend)
    source = test_file.source
    for kind, path, span in test_file.prelude:
        if kind == "load" and path is not None:
            try:
                rt.load(path)
            except GrlError as e:
                e.located(span)
                raise
        else:
            source.eval(rt, span)
    for span in test.setup:
        source.eval(rt, span)
    fixture = make_fixture(rt, source, test, options.seed)
    return rt, fixture


def cycles_of(test: TestSpec, fixture: Fixture, dt: float) -> int:
    """How many cycles the test runs: S seconds is the cycles from 0 to S inclusive."""
    if test.cycles is not None:
        return test.cycles
    if test.seconds is not None:
        return round(test.seconds / dt) + 1
    return fixture.length() or 1


def run_test(test_file: TestFile, test: TestSpec, options: Options | None = None) -> Result:
    """Run `test` of `test_file`: its Result (an error in it is a failed Result)."""
    return run_kept(test_file, test, options)[0]


def run_kept(
    test_file: TestFile, test: TestSpec, options: Options | None = None
) -> tuple[Result, Fixture | None]:
    """`run_test`, keeping the fixture that ran (its Runtime, its trace, its simulation:
    what the Python API hands on); None when the test could not be built."""
    import time as clock

    options = options or Options()
    began = clock.perf_counter()
    result = Result(test.name, test_file.source.path, test.span.line, False)
    kept: list[Fixture] = []
    try:
        with warnings.catch_warnings(), _no_fallback_log(options.backend == "c"):
            if options.backend == "c":  # a refusal is the test's error, not a warning too
                warnings.simplefilter("ignore", FallbackWarning)
            _run(test_file, test, options, result, kept)
    except GrlError as e:
        result.passed = False
        result.error = e.format()
    result.wall = clock.perf_counter() - began
    return result, (kept[0] if kept else None)


@contextlib.contextmanager
def _no_fallback_log(on: bool) -> Iterator[None]:
    """The C back end's warning that a program falls back to Python, not logged (the
    test's error says it)."""
    grl_log = logging.getLogger("grl")

    def keep(record: logging.LogRecord) -> bool:
        return not getattr(record, "grl_fallback", False)

    if on:
        grl_log.addFilter(keep)
    try:
        yield
    finally:
        grl_log.removeFilter(keep)


def _run(test_file: TestFile, test: TestSpec, options: Options, result: Result, kept: list) -> None:
    rt, fixture = build(test_file, test, options)
    kept.append(fixture)
    result.seed = fixture.seed
    n = cycles_of(test, fixture, rt.dt)
    fixture.check_names(test.expectations)
    expect.compile_all(rt, test_file.source, test.expectations, n - 1)
    if rt.fallback is not None:  # asked for C: a test on Python would not be one of C
        raise GrlError(f"the C back end cannot compile this test's program: {rt.fallback}")
    fixture.start(options.watch)
    statuses = [e.status for e in test.expectations]
    read = rt.sampler(statuses)
    decided: dict[int, Outcome] = {}
    end = (n - 1) * rt.dt
    counters = {e.index: e.counter for e in test.expectations if e.kind in expect.COUNTED}
    try:
        generation = rt.generation
        for k in range(n):
            fixture.before(k)
            if rt.generation != generation:  # an (at S (define-signal ...)): relinked
                generation = rt.generation
                read = rt.sampler(statuses)
                fixture.relinked()
            fixture.step()
            now = read()
            if options.keep_trace:
                result.trace.append((k, rt.time, *now))
            for e, status in zip(test.expectations, now):
                if status != 0 and e.index not in decided:
                    count = rt.value(counters[e.index]) if e.index in counters else None
                    decided[e.index] = _outcome(rt, fixture, e, status == 1, end, count)
    except GrlError:  # a failed cycle (its error names it), or a change the test made
        result.cycles, result.seconds = rt.cycle, rt.cycle * rt.dt
        result.summary = fixture.summary()
        raise
    result.cycles, result.seconds = n, end
    open_ = [e for e in test.expectations if e.index not in decided]
    if open_:  # the last cycle decides every expectation: a bug of grl's if not
        raise GrlError(f"internal error in grl: expectation {open_[0].index} was not decided")
    result.outcomes = [decided[e.index] for e in test.expectations]
    result.passed = all(o.passed for o in result.outcomes)
    result.summary = fixture.summary()
    if not result.passed and options.plots:
        result.plot = fixture.picture(options.plots, test, result)


def _outcome(
    rt: Runtime, fixture: Fixture, e: expect.Expectation, passed: bool, end: float, count
) -> Outcome:
    t = rt.time
    values = []
    for name in e.reads:
        try:
            values.append((name, write_string(rt.value(name))))
        except GrlError:
            continue
    why = expect.explain(e, passed, t, end, count)
    return Outcome(
        e.index, e.text, str(e.span), passed, rt.cycle - 1, t, why, values, fixture.pose()
    )
