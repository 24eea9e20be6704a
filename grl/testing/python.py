"""Behavior tests written in Python: `simulate()` (the pytest fixture `grl_sim`) runs a
program as a `define-test` would and returns the run, whose expectations are asked in
GRL's own forms:

    run = simulate("examples/wall-follow.grl", world="corridor", seconds=60)
    assert run.always("(> clearance 150)")
    assert run.expect("(after 1.0 (within 0.2 (> (rt-vector-rotation base) 0.3)))")
    run.summary, run.trace, run.frame()

A run is deterministic, so an expectation is checked by running the same test again
with the expectation compiled into its network: the same trace, cycle for cycle, and
the report `grl test` would print (`str(verdict)`).
"""

from __future__ import annotations

import os
from collections.abc import Mapping

from grl.errors import GrlError
from grl.reader import MString, register_source, write_string

from .forms import parse_test_file
from .report import text
from .run import Options, Result, run_kept
from .source import TestSource

TRUE = "#t"


class Verdict:
    """An expectation's result: true when it passed; its text is the runner's report."""

    def __init__(self, result: Result) -> None:
        self.result = result

    def __bool__(self) -> bool:
        return self.result.passed

    def __str__(self) -> str:
        return text(self.result)

    __repr__ = __str__


class Run:
    """A finished run of a program: its summary, its trace, and its expectations."""

    def __init__(
        self, clauses: str, program: MString, setup: str, seed: int, backend: str = "python"
    ) -> None:
        self._program = program
        self._clauses = clauses
        self._setup = setup
        self._seed = seed
        self._backend = backend
        self.result, fixture = self._run(f"(expect {TRUE})", watch=("*",))
        if self.result.error is not None:
            raise GrlError(self.result.error)
        self.trace = fixture.trace  # a grl Trace of every signal of the program
        self.runtime = fixture.rt
        self.simulation = getattr(fixture, "sim", None)
        self.summary: list[str] = self.result.summary
        self.cycles = self.result.cycles

    def _run(self, expectation: str, watch: tuple[str, ...] = ()):
        text = (
            f"(load {write_string(self._program)})\n"
            f'(define-test "python"\n  {self._setup}\n  {self._clauses}\n'
            f"  {expectation})\n"
        )
        source = f"<grl_sim {os.path.basename(self._program.s)}>"
        register_source(source, text)
        test_file = read_test_file_text(source, text)
        options = Options(seed=self._seed, watch=watch, backend=self._backend)
        return run_kept(test_file, test_file.tests[0], options)

    def frame(self):
        """The trace as a pandas DataFrame indexed by cycle (needs pandas)."""
        return self.trace.to_frame()

    def expect(self, expectation: str) -> Verdict:
        """Check any expectation written as in a test file: `(never (> collisions 0))`."""
        result, _ = self._run(f"(expect {expectation})")
        result.name = expectation
        return Verdict(result)

    def always(self, condition: str) -> Verdict:
        return self.expect(f"(always {condition})")

    def never(self, condition: str) -> Verdict:
        return self.expect(f"(never {condition})")

    def eventually(self, condition: str) -> Verdict:
        return self.expect(f"(eventually {condition})")

    def at_least(self, n: int, condition: str) -> Verdict:
        return self.expect(f"(at-least {int(n)} {condition})")

    def at_most(self, n: int, condition: str) -> Verdict:
        return self.expect(f"(at-most {int(n)} {condition})")


def read_test_file_text(name: str, text: str):
    """A test file from text rather than a file (the Python API's synthetic tests)."""
    return parse_test_file(TestSource(name, text))


def simulate(
    program: str,
    world: str | None = None,
    seconds: float | None = None,
    cycles: int | None = None,
    dt: float | None = None,
    inputs: Mapping[str, str] | None = None,
    setup: str = "",
    seed: int = 0,
    noise: str | None = None,
    sonar: str = "ray",
    backend: str = "python",
) -> Run:
    """Run `program` (a file) as a test would: in `world` (a bundled name or a JSON
    file), or on scripted `inputs` (name → GRL expression text); `setup` is GRL source
    evaluated first (redefinitions, `(start (plan))`); `backend="c"` on the native step
    function, as `grl test --backend c`. A Run, or a GrlError."""
    clauses = []
    if world is not None:
        clauses.append(f"(world {write_string(MString(os.path.abspath(world)))})")
        if os.path.sep not in world and not world.endswith(".json"):
            clauses[-1] = f"(world {world})"
        clauses.append(f"(sonar {sonar})")
    if noise is not None:  # grl sim's --noise text: "" the default model, "sonar=30"
        parts = [part.partition("=") for part in noise.split(",") if part.strip()]
        clauses.append("(noise" + "".join(f" ({k.strip()} {v.strip()})" for k, _, v in parts) + ")")
    if seconds is not None:
        clauses.append(f"(seconds {float(seconds)!r})")
    if cycles is not None:
        clauses.append(f"(cycles {int(cycles)})")
    if dt is not None:
        clauses.append(f"(dt {float(dt)!r})")
    if inputs:
        clauses.append("(inputs " + " ".join(f"({k} {v})" for k, v in inputs.items()) + ")")
    path = MString(os.path.abspath(program))
    return Run("\n  ".join(clauses), path, setup, seed, backend)


__all__ = ["Run", "Verdict", "simulate"]
