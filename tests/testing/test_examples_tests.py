"""Every bundled example has a behavior test file, and its tests pass (issue 27): the same
tests `grl test examples` runs in CI, run here by pytest, one item per define-test."""

from __future__ import annotations

import pytest
from testing_helpers import EXAMPLES

from grl.bundled import example_names
from grl.testing import is_test_file, read_test_file, run_test
from grl.testing.report import text

FILES = sorted(p for p in EXAMPLES.glob("*.grl") if is_test_file(p.name))
TESTS = [
    pytest.param(path, i, id=f"{path.name}::{test.name}")
    for path in FILES
    for i, test in enumerate(read_test_file(str(path)).tests)
]


def test_every_example_has_a_test_file():
    assert sorted(p.name for p in FILES) == sorted(f"{n}.test.grl" for n in example_names())


@pytest.mark.parametrize("path, index", TESTS)
def test_the_examples_tests_pass(path, index):
    tf = read_test_file(str(path))
    result = run_test(tf, tf.tests[index])
    assert result.passed, text(result)
