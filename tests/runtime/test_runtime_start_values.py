"""Issue 12: the arguments of a top-level `(start (a ...))` or a host's `start` that are
not run-time values are a located GrlError, not a TypeError from numpy."""

from __future__ import annotations

import pytest

from grl import Runtime
from grl.errors import GrlError

ACTION = "(define-action (a (target (vector 0.0 0.0))) 0)\n"


@pytest.mark.parametrize(
    ("arg", "words"),
    [
        ("(vector 'x 1)", "a vector signal must hold numbers or booleans, not #(x 1)"),
        ("car", "#<procedure car> cannot be a run-time value"),
        ('"far"', "a string cannot be a run-time value"),
    ],
)
def test_a_top_level_start_with_a_bad_argument_is_an_error_at_the_start(arg, words):
    rt = Runtime()
    with pytest.raises(GrlError) as e:
        rt.eval("\n" + ACTION + f"(start (a {arg}))")
    assert words in e.value.sentence()
    assert e.value.span.line == 3
    assert "a" not in rt.table.cells


def test_vector_arguments_from_scheme_or_the_host_are_inexact_vectors():
    rt = Runtime()
    rt.eval(
        "(define-action (b (target (vector 0.0 0.0))) (vector-ref target 1))\n"
        "(define-signal m (motor-vector b))\n(start (b (vector 1 2)))"
    )
    rt.step()
    assert rt.value("m") == 2.0 and type(rt.value("m")) is float
    rt.start("b", (3, 4))
    rt.step()
    assert rt.value("m") == 4.0
    with pytest.raises(GrlError, match="cannot be a run-time value"):
        rt.start("b", ["x", 2])
    rt.step()
    assert rt.value("m") == 4.0  # the refused start changed nothing
