"""What the runtime fuzz suite found, cut down to a few lines each, checked directly (in
this process, no watchdog): through Runtime.eval + step and through `grl check`, each
raises a GrlError (or runs) and nothing else."""

from __future__ import annotations

import re

import pytest

from grl import Runtime
from grl.cli import main
from grl.errors import CycleError, GrlError

FOUND = {
    # a combinational loop through behavior-or: kind inference in grl/behaviors/kinds.py
    # recursed until Python's limit (RecursionError from Runtime.eval)
    "loop-through-behavior-or": (
        "(define-signal x)\n(define-signal x (activation-level (behavior-or (behavior x 1.0))))\n",
        CycleError,
    ),
    # the same, an input redefined as the output that its own behavior drives
    "input-redefined-as-its-own-output": (
        "(define-input bumper #f)\n"
        "(define-signal escape (behavior bumper (rt-vector 0.0 -150.0)))\n"
        "(define-output bumper (motor-vector (behavior-or escape)))\n",
        CycleError,
    ),
    # a combinational loop through an accumulator (RecursionError from
    # grl/behaviors/kinds.py, by way of grl/compiler/link.py)
    "loop-through-an-accumulator": (
        "(define-signal x)\n"
        "(define-accumulator drive behavior-or)\n"
        "(contribute! drive (behavior (< x 1.0) (rt-vector 0.8 0.0)) 10)\n"
        "(define-signal x (activation-level drive))\n",
        CycleError,
    ),
    "input-redefined-as-an-output-through-an-accumulator": (
        "(define-input sonar (make-vector 8 1.0))\n"
        "(define-signal nearest (vector-min sonar))\n"
        "(define-accumulator drive behavior-or)\n"
        "(contribute! drive (behavior (< nearest 1.0) (rt-vector 0.8 0.0)) 10)\n"
        "(define-output sonar (motor-vector drive))\n",
        CycleError,
    ),
}


@pytest.mark.parametrize("name", sorted(FOUND))
def test_eval_and_step_raise_a_grl_error(name):
    text, error = FOUND[name]
    rt = Runtime()
    with pytest.raises(GrlError) as e:
        rt.eval("\n" + text, f"<{name}>")
        rt.step(10)
    assert isinstance(e.value, error), e.value
    assert e.value.span is not None and e.value.span.line > 1
    rt.step()  # the runtime goes on with the program it had


@pytest.mark.parametrize("name", sorted(FOUND))
def test_grl_check_reports_a_located_error(name, tmp_path, capsys):
    text, _ = FOUND[name]
    path = tmp_path / f"{name}.grl"
    path.write_text(text, encoding="utf-8")
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"{path}:") and "Traceback" not in err


@pytest.mark.parametrize(
    "text, col, words",
    [
        # an action's argument whose initial value is a procedure, outside any definition
        (
            "(define (wrap a) a)\n(action (wrap sin) 0.0)",
            1,
            "#<procedure sin> cannot be a run-time",
        ),
        # a state element of a string, outside any definition
        ('(list (integrator "drive"))', 7, 'a string cannot be a run-time value ("drive")'),
        # a signal if whose arm is a procedure, outside any definition: the whole form
        (
            "(define-input a 1.0)\n"
            "(define-signal avoid (behavior (< a 2) (rt-vector 0.0 0.0)))\n"
            "(list (if (activation-level avoid) < 3))",
            1,
            "#<procedure <> cannot be a run-time value",
        ),
        # inside a definition: the call, not the whole definition
        ('(define-signal i (integrator "drive"))', 18, "a string cannot be a run-time value"),
    ],
)
def test_an_error_raised_inside_a_call_is_located_at_the_call(text, col, words):
    # the fuzz suite found these without a location: a GrlError raised by a procedure
    # that the Scheme called passed through without the call's place
    rt = Runtime()
    with pytest.raises(GrlError, match=re.escape(words)) as e:
        rt.eval("\n" + text, "<located>")
    assert (e.value.span.source, e.value.span.line, e.value.span.col) == (
        "<located>",
        1 + text.count("\n") + 1,
        col,
    )
