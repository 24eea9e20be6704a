"""Issue 12, behaviors: arbitration that reads itself is a combinational loop (not a
RecursionError), and the composers check their arguments at the user's call."""

from __future__ import annotations

import pytest

from grl import Runtime
from grl.errors import CycleError, SchemeError


def test_a_behavior_whose_activation_is_the_output_it_drives_is_a_loop():
    rt = Runtime()
    # the loop is named through the behavior it passes (the linker resolves escape
    # when behavior-or asks what it is)
    with pytest.raises(CycleError, match="combinational loop: bumper -> escape -> bumper") as e:
        rt.eval(
            "\n(define-input bumper #f)\n"
            "(define-signal escape (behavior bumper (rt-vector 1.0 -150.0)))\n"
            "(define-output bumper (motor-vector (behavior-or escape)))"
        )
    assert e.value.span.line == 4
    assert "escape" not in rt.table.cells


@pytest.mark.parametrize(
    ("call", "words"),
    [
        (
            "(compose-activation not 5)",
            "compose-activation: expected a behavior (argument 2), got 5",
        ),
        (
            "(compose-motor-vector 5 wander)",
            "compose-motor-vector: expected a procedure (argument 1)",
        ),
        ("(compose-activation not (rt-vector 1 2))", "expected a behavior (argument 2)"),
    ],
)
def test_a_composer_with_a_bad_argument_is_an_error_at_the_users_call(call, words):
    rt = Runtime()
    rt.eval("(define-signal wander (behavior #t (rt-vector 0.0 300.0)))")
    with pytest.raises(SchemeError) as e:
        rt.eval(f"\n(define-signal calm {call})", "prog.grl")
    assert words in e.value.sentence()
    assert (e.value.span.source, e.value.span.line, e.value.span.col) == ("prog.grl", 2, 21)


def test_composers_still_compose():
    rt = Runtime()
    rt.eval(
        "(define-signal wander (behavior 0.5 (rt-vector 1.0 300.0)))\n"
        "(define-signal calm (compose-activation (lambda (a) (* a 2)) wander))\n"
        "(define-signal slow (compose-motor-vector (lambda (m) (* m 0.5)) wander))"
    )
    rt.step()
    assert rt.value("calm")["activation-level"] == 1.0
    assert rt.value("slow")["motor-vector"]["translation"] == 150.0
