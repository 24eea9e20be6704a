"""SPEC §3, §5, §6, §8.1: every run-time operator (and state element, and lifted
procedure), applied to 0-4 arguments of every kind
(number, boolean, symbol and vector signals, groups, constants of every sort), gives
either a network that runs or a located GrlError: nothing else escapes, nothing hangs.

Through `Runtime.eval` + `step` for every case with up to two arguments and a sample
of those with three and four (each argument position takes every kind) in a plain
definition, and for every case of up to one argument inside a behavior (where
arbitration reads the signals' structure);
through `grl check` on a file for a sample of each operator's cases. `--slow` sweeps
every list of three arguments, and many more through `grl check`.
"""

from __future__ import annotations

import contextlib
import io
import itertools
import random
import signal

import pytest

from grl import Runtime
from grl.cli import main
from grl.errors import GrlError, RunError

# every operator with every kind of argument: in CI, not in the fast tier
pytestmark = pytest.mark.slow

PRELUDE = """
(define-input s 1.0)
(define-input n 3)
(define-input b #f)
(define-input y 'a)
(define-input v (make-vector 4 1.0))
(define-input bv (make-vector 4 #f))
(define-signal g (rt-vector s 1.0))
(define-signal h (behavior b (rt-vector s 0.0)))
"""

KINDS = [
    "s",
    "n",
    "b",
    "y",
    "v",
    "bv",  # number (inexact, exact), boolean, symbol, vectors
    "g",
    "h",  # groups: an rt-vector, a behavior
    "2",
    "0.5",
    "-1",
    "#t",
    "'a",
    "99999999999999999999",
    "+nan.0",  # constants
    "#(1 2)",
    '"x"',
    "+",  # a Scheme vector, a string, a procedure
]

OPERATORS = (
    """
+ - * / quotient remainder modulo abs min max floor ceiling round truncate sqrt exp log
sin cos tan asin acos atan expt square exact inexact = < > <= >= not eq? eqv? equal?
zero? positive? negative? even? odd? clamp
vector-ref vector-length vector-max vector-min vector-arg-max vector-arg-min vector-reduce
vector-region vector-region-circular vector-min-region vector
behavior activation-level motor-vector compose-activation compose-motor-vector
behavior-or behavior-max behavior-+ weighted-sum behavior-average suppress inhibit
rt-vector xy-vector rt-vector-rotation xy-vector-y if
previous integrator latch rising-edge falling-edge toggle true-time
""".split()
    + ["(lift +)", "(lift (lambda (x) (* x 2)))"]
)

CONTEXTS = ["(define-signal a {})", "(define-signal a (behavior-or (behavior #t {}) h))"]

SECONDS = 5.0
"""Per case: far more than any case takes (milliseconds); a region of 10^8 elements or
an exponent of 10^20 would take minutes."""


class Hang(Exception):
    pass


@contextlib.contextmanager
def time_limit(what: str):
    def alarm(*_):
        raise Hang(f"{what} ran for more than {SECONDS} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, SECONDS)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def argument_lists(op: str, full: int = 2, longest: int = 4) -> list[tuple]:
    """Every argument list of up to `full` arguments; for longer ones up to `longest`,
    every kind at every position, the others drawn at random (seeded by the operator)."""
    rng = random.Random(op)
    out = [args for k in range(full + 1) for args in itertools.product(KINDS, repeat=k)]
    for k in range(full + 1, longest + 1):
        for position in range(k):
            for kind in KINDS:
                args = [rng.choice(KINDS) for _ in range(k)]
                args[position] = kind
                out.append(tuple(args))
    return out


def expression(op: str, args: tuple) -> str:
    return f"({op}{''.join(' ' + a for a in args)})"


def check_error(e: GrlError, text: str) -> None:
    e.format()  # what a user is shown must itself be printable
    if not isinstance(e, RunError):  # a program's mistake points into the program
        assert e.span is not None, f"{text}: {e.sentence()} has no location"


@pytest.mark.parametrize("op", OPERATORS)
def test_an_operator_with_any_arguments_gives_a_network_or_a_grl_error(op, request):
    slow = request.config.getoption("--slow")  # every list of 3 arguments too
    rt = Runtime()
    rt.eval(PRELUDE)
    cases = [(CONTEXTS[0], args) for args in argument_lists(op, full=3 if slow else 2)]
    cases += [
        (CONTEXTS[1], args)
        for args in (argument_lists(op, full=2) if slow else argument_lists(op, full=1, longest=1))
    ]
    for ctx, args in cases:
        text = ctx.format(expression(op, args))
        with time_limit(text):
            try:
                rt.eval(text)
                rt.step()
            except GrlError as e:
                check_error(e, text)


def check_cases(op: str, slow: bool) -> list[tuple]:
    """A few argument lists per operator for the command line (each check starts a
    Runtime): one each of 1, 2 and 3 arguments, kinds in turn, so that over the
    operators every kind meets every position; with --slow, every list of up to one
    argument and a sample of the longer ones."""
    if slow:
        return argument_lists(op, full=1)
    start = OPERATORS.index(op)
    return [tuple(KINDS[(start + 5 * k + i) % len(KINDS)] for i in range(k)) for k in (1, 2, 3)]


@pytest.mark.parametrize("op", OPERATORS)
def test_grl_check_of_an_operator_with_any_arguments_prints_one_located_error(
    op, tmp_path, request
):
    for args in check_cases(op, request.config.getoption("--slow")):
        path = tmp_path / "case.grl"
        path.write_text(PRELUDE + "\n" + CONTEXTS[0].format(expression(op, args)) + "\n")
        out, err = io.StringIO(), io.StringIO()
        with (
            time_limit(str(args)),
            contextlib.redirect_stdout(out),
            contextlib.redirect_stderr(err),
        ):
            status = main(["check", str(path)])
        assert status in (0, 1)
        if status == 1:
            assert err.getvalue().startswith(f"{path}:"), err.getvalue()
            assert "Traceback" not in err.getvalue()
        else:
            assert out.getvalue().startswith(f"{path}: ok")


@pytest.mark.parametrize(
    "text",
    [
        "(vector-region-circular s 12)",
        "(vector-min-region v)",
        "(vector-ref v)",
        "(behavior-or (behavior #t (vector-region v 0)) h)",
        "(vector-region-circular v 0 100000000)",
        "(make-vector 2 99999999999999999999)",
        "(if (< s 1) (rt-vector 1.0 0.0) 300.0)",
        "(expt n 99999999999999999999)",
    ],
)
def test_grl_check_of_the_reported_escapes_is_one_located_line(text, tmp_path):
    path = tmp_path / "case.grl"
    path.write_text(PRELUDE + "\n(define-signal a " + text + ")\n")
    err = io.StringIO()
    with (
        time_limit(text),
        contextlib.redirect_stdout(io.StringIO()),
        contextlib.redirect_stderr(err),
    ):
        status = main(["check", str(path)]) if "expt" not in text else None
    if status is None:  # links; its first cycle must refuse the huge power, at once
        rt = Runtime()
        rt.load(str(path))
        with time_limit(text), pytest.raises(RunError, match="too large"):
            rt.step()
        return
    assert status == 1
    first = err.getvalue().splitlines()[0]
    assert first.startswith(f"{path}:11:"), first
    assert "Traceback" not in err.getvalue()
