"""SPEC §3: signal-aware conditionals (multiplexers), signal procedures,
define-signal-procedure, and `(lift f)` for Scheme procedures and Python callables."""

from __future__ import annotations

import re

import numpy as np
import pytest

from grl import Runtime
from grl.errors import GrlError
from grl.reader import write_string
from grl.reader.datum import Symbol


def trace(src: str, names: list[str], cycles: int, rt: Runtime | None = None) -> dict:
    rt = rt or Runtime()
    rt.eval(src)
    t = rt.trace(names)
    rt.step(cycles)
    return {n: t.column(n) for n in names}


def sym(*names: str) -> list:
    return [Symbol.intern(n) if isinstance(n, str) else n for n in names]


@pytest.mark.parametrize(
    ("expr", "expected"),
    [
        # cycle:                                                   0  1  2  3  4
        ("(if (odd? cycle) 1 2)", [2, 1, 2, 1, 2]),
        (
            "(cond ((= cycle 0) 'zero) ((< cycle 3) 'small) (else 'big))",
            sym("zero", "small", "small", "big", "big"),
        ),
        ("(case cycle ((0 1) 'a) ((2) 'b) (else 'c))", sym("a", "a", "b", "c", "c")),
        ("(and (odd? cycle) 7)", [False, 7, False, 7, False]),
        ("(or (odd? cycle) 8)", [8, True, 8, True, 8]),
        ("(and (> cycle 0) (< cycle 3))", [False, True, True, False, False]),
        ("(when (odd? cycle) 5)", [False, 5, False, 5, False]),
        ("(unless (odd? cycle) 5)", [5, False, 5, False, 5]),
        ("(cond ((> cycle 2) 'late))", [False, False, False] + sym("late", "late")),
        ("(if #t cycle 99)", [0, 1, 2, 3, 4]),
    ],
)
def test_conditionals_on_signals_build_multiplexers(expr, expected):
    assert trace(f"(define-signal x {expr})", ["x"], 5)["x"] == expected


def test_an_ordinary_test_chooses_which_circuit_to_build():
    rt = Runtime()
    rt.eval("(define fast #f)\n(define-signal x (if fast (* 10 cycle) cycle))")
    assert "10" not in rt.generated_source("x")
    rt.step(3)
    assert rt.value("x") == 2


def test_state_in_both_arms_advances_every_cycle():
    # both integrators run every cycle; the multiplexer only chooses
    # cycle: 0    1     2    3     4
    # a:     0.0  0.01  0.02 0.03  0.04   (integrator 1)
    # b:     0.0  0.1   0.2  0.3   0.4    (integrator 10)
    # x:     b    a     b    a     b
    got = trace(
        "(define-signal x (if (odd? cycle) (integrator 1 0.0) (integrator 10 0.0)))", ["x"], 5
    )
    assert got["x"] == [0.0, 0.01, 0.2, 0.03, 0.4]


def test_state_in_case_arms_advances_every_cycle():
    src = "(define-signal x (case (remainder cycle 3) ((0) (previous cycle -1)) (else (integrator 1 0.0))))"
    assert trace(src, ["x"], 5)["x"] == [-1, 0.01, 0.02, 2, 0.04]


def test_a_plain_define_whose_body_lifts_is_a_signal_procedure():
    src = """(define (avoid-turn r) (* -1 (- 1000 r)))
(define (blocked? r) (< r 500))
(define-signal turn (avoid-turn (* 100 cycle)))
(define-signal b (blocked? (* 100 cycle)))"""
    got = trace(src, ["turn", "b"], 7)
    assert got["turn"] == [-1000, -900, -800, -700, -600, -500, -400]
    assert got["b"] == [True] * 5 + [False] * 2


def test_a_signal_procedure_applied_to_constants_computes_at_once():
    rt = Runtime()
    rt.eval("(define (avoid-turn r) (* -1 (- 1000 r)))")
    assert rt.eval("(avoid-turn 400)") == -600


def test_define_signal_procedure():
    src = """(define-signal-procedure (twice y) (* 2 y))
(define-signal-procedure (pick test a b) (if test a b))
(define-signal t (twice cycle))
(define-signal p (pick (odd? cycle) 'odd 'even))"""
    rt = Runtime()
    got = trace(src, ["t", "p"], 3, rt)
    assert got["t"] == [0, 2, 4]
    assert got["p"] == sym("even", "odd", "even")
    assert rt.eval("(twice 21)") == 42


def test_lift_of_a_scheme_procedure():
    src = """(define (size z) (if (> z 2) 'big 'small))
(define-signal s ((lift size) cycle))
(define (total v) (apply + (vector->list v)))
(define-input readings (vector 1.0 2.0 3.5))
(define-signal t ((lift total) readings))
(define (doubled v) (vector-map (lambda (x) (* 2 x)) v))
(define-signal d ((lift doubled) readings))"""
    rt = Runtime()
    got = trace(src, ["s"], 4, rt)
    assert got["s"] == sym("small", "small", "small", "big")
    assert rt.value("t") == 6.5  # a Scheme procedure sees a Scheme vector
    assert isinstance(rt.value("d"), np.ndarray) and rt.value("d").tolist() == [2.0, 4.0, 7.0]


def test_lift_of_a_python_callable_given_with_define():
    calls = []

    def hypot(x, y):
        calls.append((x, y))
        return (x * x + y * y) ** 0.5

    rt = Runtime()
    rt.define("hypot", hypot)
    rt.define("width", lambda v: int(v.shape[0]))
    rt.eval("""(define-input v (vector 0.0 0.0 0.0))
(define-signal h ((lift hypot) (* 3 cycle) (* 4 cycle)))
(define-signal w ((lift width) v))""")
    t = rt.trace(["h"])
    rt.step(3)
    assert t.column("h") == [0.0, 5.0, 10.0]
    assert calls == [(0, 0), (3, 4), (6, 8)]  # called every cycle with current values
    assert rt.value("w") == 3  # a Python callable gets the whole vector


def test_lift_applied_to_constants_calls_at_once():
    rt = Runtime()
    rt.define("inc", lambda x: x + 1)
    assert rt.eval("((lift inc) 41)") == 42


def test_a_signal_prints_with_its_serial_and_name():
    rt = Runtime()
    anonymous = rt.eval("(+ cycle 1)")
    named = rt.eval("(define-signal front-range (+ cycle 1))")
    assert re.fullmatch(r"#\{signal \d+\}", write_string(anonymous))
    assert re.fullmatch(r"#\{signal \d+ front-range\}", write_string(named))
    assert rt.eval("(+ 1 2)") == 3  # no signal argument: plain Scheme


@pytest.mark.parametrize(
    "src", ["(define-signal k 3)", "(define-signal k #t)", "(define-signal k 'north)"]
)
def test_a_number_boolean_or_symbol_is_a_constant_signal(src):
    rt = Runtime()
    rt.eval(src + "\n(define-signal same (eqv? k k))")
    rt.step(2)
    assert write_string(rt.value("k")) == src.split()[-1].rstrip(")").lstrip("'")
    assert rt.value("same") is True


def test_a_python_callable_returning_a_numpy_boolean_is_a_proper_test():
    rt = Runtime()
    rt.define("near", lambda v: v.min() < 5)  # np.bool_, which `is False` would miss
    rt.eval("(define-input s (vector 0.0 7.0))\n(define-signal k (if ((lift near) s) 'near 'far))")
    rt.step()
    assert rt.value("k") is Symbol.intern("near")
    rt.set_input("s", [9.0, 9.0])
    rt.step()
    assert rt.value("k") is Symbol.intern("far")


@pytest.mark.parametrize(
    ("expr", "values"),
    [
        # each arithmetic primitive and comparison, a signal in any position
        ("(+ 1 a 2.5)", [4.5, 5.5, 6.5]),
        ("(- a)", [-1.0, -2.0, -3.0]),
        ("(- 10 a)", [9.0, 8.0, 7.0]),
        ("(* a a)", [1.0, 4.0, 9.0]),
        ("(/ 6 a)", [6.0, 3.0, 2.0]),
        ("(min 2 a)", [1.0, 2.0, 2.0]),
        ("(max a 2)", [2.0, 2.0, 3.0]),
        ("(clamp a 1.5 2.5)", [1.5, 2.0, 2.5]),
        ("(< 1 a)", [False, True, True]),
        ("(= a 2)", [False, True, False]),
        ("(>= 2 a)", [True, True, False]),
        ("(abs (- a))", [1.0, 2.0, 3.0]),
        ("(square a)", [1.0, 4.0, 9.0]),
        ("(zero? (- a 2))", [False, True, False]),
        ("(positive? (- a 2))", [False, False, True]),
    ],
)
def test_arithmetic_on_a_signal_builds_a_signal(expr, values):
    rt = Runtime()
    rt.eval(f"(define-input a 1.0) (define-signal s {expr})")
    seen = []
    for a in (1.0, 2.0, 3.0):
        rt.set_input("a", a)
        rt.step()
        seen.append(rt.value("s"))
    assert seen == values


@pytest.mark.parametrize(
    ("src", "message", "where"),
    [
        # the arithmetic looks for a signal before it checks its arguments: what a
        # wrong argument beside a signal gives stays what it was
        (
            '(define-signal s (+ "x" a))',
            'link error: a string cannot be a run-time value ("x")',
            "<t>:1:18",
        ),
        (
            "(define-signal s (clamp a 1))",
            "error: clamp: wrong number of arguments: expected exactly 3, got 2",
            "<t>:1:18",
        ),
        ("(define-signal s (+ 'q a))", "link error: +: type clash: q is a symbol", "<t>:1:1"),
        ("(car a)", "error: car: expected a pair, got #{signal", "<t>:1:1"),
        ('(+ "x" 1)', 'error: +: expected a number (argument 1), got "x"', "<t>:1:1"),
    ],
)
def test_a_wrong_argument_beside_a_signal_is_reported_as_before(src, message, where):
    rt = Runtime()
    rt.eval("(define-input a 1.0)")
    with pytest.raises(GrlError) as e:
        rt.eval(src, "<t>")
    first = e.value.format().splitlines()[0]
    assert first.startswith(f"{where}: {message}"), first
