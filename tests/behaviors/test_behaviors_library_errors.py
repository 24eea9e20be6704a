"""A mistake in an argument of a library procedure written in GRL (motors.grl) is
reported at the program's call of it, named by that procedure, with the library's
line in the backtrace (issue 12's fuzz run found it located inside the library)."""

from __future__ import annotations

import pytest

from grl import Runtime
from grl.cli import main
from grl.errors import SchemeError

CASES = [
    ("(xy->rt 0.8 0.0)", "xy->rt: xy-vector-x: expected an xy-vector, got 0.8", 15),
    ("(saturate 'a 1)", "saturate: clamp: expected a number (argument 1), got a", 23),
    ("(saturate (rt-vector 1 2) (vector 1 2 3))", "saturate: -: expected a number, got", 23),
]


@pytest.mark.parametrize(("call", "sentence", "library_line"), CASES)
def test_through_the_runtime_the_error_is_at_the_users_call(call, sentence, library_line):
    rt = Runtime()
    rt.eval("(define-signal m (rt-vector 0.0 1.0))")
    with pytest.raises(SchemeError) as e:
        rt.eval(f"(define-input goal 1.0)\n(define-signal m {call})", "prog.grl")
    assert e.value.sentence().startswith(sentence)
    assert (e.value.span.source, e.value.span.line, e.value.span.col) == ("prog.grl", 2, 18)
    inner, outer = e.value.backtrace[0][1], e.value.backtrace[-1][1]
    assert inner.source.endswith("motors.grl") and inner.line == library_line
    assert (outer.source, outer.line, outer.col) == ("prog.grl", 2, 18)
    rt.step()  # rejected: the program before it runs on
    assert repr(rt.value("m")) == "(rt-vector 0.0 1.0)"


@pytest.mark.parametrize(("call", "sentence", "library_line"), CASES)
def test_grl_check_prints_the_users_call(call, sentence, library_line, tmp_path, capsys):
    path = tmp_path / "prog.grl"
    path.write_text(f"(define-input goal 1.0)\n(define-signal m {call})\n", encoding="utf-8")
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err
    first, excerpt = err.splitlines()[:2]
    assert first.startswith(f"{path}:2:18: error: {sentence}")
    assert excerpt.strip() == f"(define-signal m {call})"
    assert f"motors.grl:{library_line}:" in err  # the library's line, as context
    assert "Traceback" not in err


def test_a_mistake_inside_the_users_own_procedure_stays_where_it_is():
    rt = Runtime()
    with pytest.raises(SchemeError) as e:
        rt.eval("(define (ahead v)\n  (xy-vector-x v))\n(define-signal m (ahead 0.8))", "prog.grl")
    assert e.value.sentence() == "xy-vector-x: expected an xy-vector, got 0.8"
    assert (e.value.span.line, e.value.span.col) == (2, 3)


def test_a_library_procedure_called_by_the_users_procedure_is_placed_in_it():
    # the innermost call from the program's own code is the place
    rt = Runtime()
    with pytest.raises(SchemeError) as e:
        rt.eval(
            "(define (steer g)\n  (* 2 (xy->rt g 1.0)))\n(define-signal m (steer 0.8))", "prog.grl"
        )
    assert e.value.sentence() == "xy->rt: xy-vector-x: expected an xy-vector, got 0.8"
    assert (e.value.span.line, e.value.span.col) == (2, 8)
    # a tail call leaves no frame of its own: the call of the procedure making it is
    # the innermost one left in the program
    with pytest.raises(SchemeError) as e:
        rt.eval("(define (steer g)\n  (xy->rt g 1.0))\n(define-signal m (steer 0.8))", "prog.grl")
    assert e.value.sentence() == "steer: xy-vector-x: expected an xy-vector, got 0.8"
    assert (e.value.span.line, e.value.span.col) == (3, 18)
