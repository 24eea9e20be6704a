"""Behavior tests: `grl test`, temporal expectations, the pytest plugin and fixtures.

    from grl.testing import read_test_file, run_test

A test file (`*.test.grl`, `test_*.grl`) loads a program and holds `define-test` forms
(grl/testing/forms.py); each runs in a fresh Runtime on the simulator or on scripted
inputs, its expectations compiled into the network (grl/testing/expect.py). The guide is
docs/testing.md. A host on the public API only.
"""

from grl.testing.forms import PATTERNS, TestFile, TestSpec, is_test_file, read_test_file
from grl.testing.run import Options, Outcome, Result, run_test

__all__ = [
    "PATTERNS",
    "Options",
    "Outcome",
    "Result",
    "TestFile",
    "TestSpec",
    "is_test_file",
    "read_test_file",
    "run_test",
]
