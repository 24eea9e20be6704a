"""R7RS system interface (6.14): time, features, the process context, exit."""

from __future__ import annotations

import os
import sys
import time

from grl.reader.datum import MString, Pair, make_list, sym
from grl.scheme.lib.args import string_arg
from grl.scheme.primitives import primitive

_FEATURES = ("r7rs", "exact-closed", "ratios", "full-unicode", "grl", "python")


class SchemeExit(BaseException):  # not an error: a request to stop
    """Raised by `exit` and `emergency-exit`; the host catches it and stops.

    A BaseException, like SystemExit, so that no `except Exception` on the way up
    mistakes it for an error. Cleanup (dynamic-wind, try/finally) runs as it passes,
    except that an emergency exit asks the host to skip its own cleanup.
    """

    def __init__(self, code: int, emergency: bool = False) -> None:
        super().__init__(code)
        self.code = code
        self.emergency = emergency


def exit_code(obj: object) -> int:
    """The process status for the argument of `exit`: #t or none is 0, #f is 1."""
    if obj is True:
        return 0
    if obj is False:
        return 1
    if type(obj) is int:
        return obj
    return 0


@primitive("exit", 0, 1)
def exit_(obj: object = True) -> object:
    raise SchemeExit(exit_code(obj))


@primitive("emergency-exit", 0, 1)
def emergency_exit(obj: object = True) -> object:
    raise SchemeExit(exit_code(obj), emergency=True)


@primitive("current-second", 0)
def current_second() -> float:
    return time.time()


@primitive("current-jiffy", 0)
def current_jiffy() -> int:
    return time.perf_counter_ns()


@primitive("jiffies-per-second", 0)
def jiffies_per_second() -> int:
    return 1_000_000_000


@primitive("features", 0)
def features() -> object:
    return make_list(sym(f) for f in _FEATURES)


@primitive("command-line", 0)
def command_line() -> object:
    return make_list(MString(a) for a in sys.argv)


@primitive("get-environment-variable", 1)
def get_environment_variable(name: object) -> object:
    value = os.environ.get(string_arg("get-environment-variable", name).s)
    return False if value is None else MString(value)


@primitive("get-environment-variables", 0)
def get_environment_variables() -> object:
    return make_list(Pair(MString(k), MString(v)) for k, v in os.environ.items())
