"""What an arbitration knows of its arguments is the linker's answer (issue 13): the
build of a behavior-or asks the linker what each argument is, so a clash is found
wherever the linker can see it, and a loop back to the arbitration is the linker's
CycleError naming the cells it passes through."""

from __future__ import annotations

import pytest

from grl import Runtime
from grl.cli import main
from grl.errors import CycleError, LinkError

PRELUDE = """(define-input s 1.0)
(define-input b #f)
(define-signal g (rt-vector s 1.0))
(define-signal h (behavior b (rt-vector s 0.0)))
"""


def check(tmp_path, capsys, text: str) -> str:
    """`grl check` of `text`: its one error line (it must fail)."""
    path = tmp_path / "prog.grl"
    path.write_text(text, encoding="utf-8")
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return err.replace(str(path), "prog.grl")


@pytest.mark.parametrize(
    ("text", "loop", "line"),
    [
        (
            "(define-signal x)\n"
            "(define-accumulator drive behavior-or)\n"
            "(contribute! drive (behavior (< x 1.0) (rt-vector 0.8 0.0)) 10)\n"
            "(define-signal x (activation-level drive))\n",
            "x -> drive -> x",
            4,
        ),
        (
            "(define-input sonar (make-vector 8 1.0))\n"
            "(define-signal nearest (vector-min sonar))\n"
            "(define-accumulator drive behavior-or)\n"
            "(contribute! drive (behavior (< nearest 1.0) (rt-vector 0.8 0.0)) 10)\n"
            "(define-output sonar (motor-vector drive))\n",
            "sonar -> drive -> nearest -> sonar",
            5,
        ),
    ],
)
def test_a_loop_through_an_accumulator_names_its_cells(text, loop, line, tmp_path, capsys):
    rt = Runtime()
    with pytest.raises(CycleError) as e:
        rt.eval(text, "prog.grl")
    assert f"combinational loop: {loop} (put a previous or integrator" in e.value.sentence()
    assert (e.value.span.source, e.value.span.line, e.value.span.col) == ("prog.grl", line, 1)
    err = check(tmp_path, capsys, text)
    assert err.startswith(f"prog.grl:{line}:1: ") and f"combinational loop: {loop}" in err


@pytest.mark.parametrize(
    "motor",
    ["(activation-level h)", "(rt-vector-rotation g)", "s"],
)
def test_a_motor_vector_read_through_a_field_clashes(motor, tmp_path, capsys):
    # the field of a cell is a scalar once linked; before the linker answered for
    # the arbitration, only the last of these was known to be one
    rt = Runtime()
    rt.eval(PRELUDE + "(define-signal a (behavior-or h))")
    text = f"\n(define-signal a (behavior-or (behavior #t {motor}) h))"
    with pytest.raises(LinkError) as e:
        rt.eval(text, "prog.grl")
    words = (
        "behavior-or: the motor vectors do not agree: argument 1's is a scalar, h's is an rt-vector"
    )
    assert words in e.value.sentence()
    assert (e.value.span.line, e.value.span.col) == (2, 1)
    rt.step()  # the program before it runs on
    assert repr(rt.value("a")) == "(behavior #f (rt-vector 1.0 0.0))"
    assert words in check(tmp_path, capsys, PRELUDE + text)


def test_an_action_under_arbitration():
    # an action's activation is its trigger (a register: typed once the actions are
    # linked, so counted as a boolean or a number), its motor vector its argument's
    rt = Runtime()
    rt.eval(
        "(define-input near #f)\n"
        "(define-action (push (force 0.0)) (terminate-when near) (* force 2))\n"
        "(define-signal steady (behavior 0.5 1.0))\n"
        "(define-signal total (behavior-+ push steady))\n"
        "(define-signal first (behavior-or push steady))\n"
    )
    trace = []
    for cycle in range(5):
        if cycle == 1:
            rt.start("push", 3.0)
        if cycle == 3:
            rt.set_input("near", True)
        rt.step()
        trace.append((repr(rt.value("total")), repr(rt.value("first"))))
    idle = ("(behavior 0.5 0.5)", "(behavior #t 1.0)")  # 0.5 * 1.0; steady's motor
    pushing = ("(behavior 1.5 6.5)", "(behavior #t 6.0)")  # 1 + 0.5, 1 * 6 + 0.5 * 1.0
    # started from cycle 1; near seen in cycle 3 clears the trigger for cycle 4
    assert trace == [idle, pushing, pushing, pushing, idle]


def test_a_behavior_given_twice_is_arbitrated_once():
    rt = Runtime()
    rt.eval(PRELUDE + "(define-signal a (behavior-max h h))")
    rt.set_input("b", True)
    rt.set_input("s", 2.0)
    rt.step()
    assert repr(rt.value("a")) == "(behavior #t (rt-vector 2.0 0.0))"
    assert " if " not in rt.generated_source("a")  # the same parts: nothing to choose
