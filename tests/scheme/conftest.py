"""Fixtures of the Scheme conformance suite: evaluate text in a fresh Interpreter.

`run(src)` is the R7RS `write` text of the last value, `show(src)` its `display`
text, `ev(src)` the value itself, `err(src)` the `SchemeError` the text raises and
`syntax_err(src)` the error a malformed special form raises. Every call makes a new
`Interpreter`, so cases never see each other's definitions. The imports are inside
the fixtures so that a module of the implementation that does not import yet fails
each test, not the collection of the whole suite.
"""

from __future__ import annotations

import signal

import pytest

SOURCE = "<test>"

TIME_LIMIT = 60
"""Seconds one test of this suite may run: a loop that never ends fails instead of hanging."""

OUR_MODULES = ("test_r7rs_", "test_macros_hygiene", "test_scheme_errors", "test_tail_calls")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    """Fail (not hang) a test of this suite's modules that runs longer than TIME_LIMIT.

    Armed around the test function only, so reporting a failure is never cut short.
    """
    name = getattr(item.module, "__name__", "").rpartition(".")[2]
    if not name.startswith(OUR_MODULES) or not hasattr(signal, "SIGALRM"):
        yield
        return

    def expire(signum, frame):
        # pytest.fail raises a BaseException, so no `except Exception` in the interpreter
        # turns it into a SchemeError that an `err` check would accept
        pytest.fail(f"ran longer than {TIME_LIMIT} s", pytrace=False)

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, TIME_LIMIT)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _fresh():
    from grl.scheme import Interpreter

    return Interpreter()


@pytest.fixture
def interp():
    """A fresh Interpreter, for tests that evaluate several texts in one environment."""
    return _fresh()


@pytest.fixture
def ev():
    """Evaluate `src` in a fresh Interpreter; return the last value."""

    def _ev(src: str):
        return _fresh().eval_string(src, source=SOURCE)

    return _ev


@pytest.fixture
def run():
    """Evaluate `src` in a fresh Interpreter; return `write_string` of the last value."""
    from grl.reader import write_string

    def _run(src: str) -> str:
        return write_string(_fresh().eval_string(src, source=SOURCE))

    return _run


@pytest.fixture
def show():
    """Evaluate `src` in a fresh Interpreter; return `display_string` of the last value."""
    from grl.reader import display_string

    def _show(src: str) -> str:
        return display_string(_fresh().eval_string(src, source=SOURCE))

    return _show


@pytest.fixture
def err():
    """Evaluate `src` in a fresh Interpreter; return the SchemeError it must raise."""
    from grl.errors import SchemeError

    def _err(src: str):
        with pytest.raises(SchemeError) as info:
            _fresh().eval_string(src, source=SOURCE)
        return info.value

    return _err


@pytest.fixture
def syntax_err():
    """Like `err`, for malformed special forms.

    The contract says errors are `SchemeError`; a checker built on a syntax-error
    helper may raise `GrlSyntaxError` instead. Both are accepted, nothing else is.
    """
    from grl.errors import GrlSyntaxError, SchemeError

    def _syntax_err(src: str):
        with pytest.raises((SchemeError, GrlSyntaxError)) as info:
            _fresh().eval_string(src, source=SOURCE)
        return info.value

    return _syntax_err
