"""Behavior tests: `grl test`, temporal expectations, the pytest plugin and fixtures.

    from grl.testing import read_test_file, run_test, simulate

A test file (`*.test.grl`, `test_*.grl`) loads a program and holds `define-test` forms
(grl/testing/forms.py); each runs in a fresh Runtime on the simulator or on scripted
inputs, its expectations compiled into the network (grl/testing/expect.py). The guide is
docs/testing.md. A host on the public API only. The names are imported on first use, so
that the pytest plugin, loaded into every pytest session, costs nothing until used.
"""

from grl.testing.names import PATTERNS, is_test_file

_LAZY = {
    "TestFile": "forms",
    "TestSpec": "forms",
    "read_test_file": "forms",
    "Options": "run",
    "Outcome": "run",
    "Result": "run",
    "run_test": "run",
    "Run": "python",
    "Verdict": "python",
    "simulate": "python",
}

__all__ = ["PATTERNS", "is_test_file", *_LAZY]


def __getattr__(name: str) -> object:
    if name in _LAZY:
        from importlib import import_module

        return getattr(import_module(f"grl.testing.{_LAZY[name]}"), name)
    raise AttributeError(f"module 'grl.testing' has no attribute {name!r}")
