"""Types known at link time (grl/compiler/certain.py): where a node is certainly a float,
an exact integer or a boolean, the step function uses plain Python (`b if b < a else
a`, no float() around clamp, plain truth tests) and gives exactly what the general code
gives: the same values, of the same exactness, cycle by cycle."""

from __future__ import annotations

import math

import pytest

from grl import Runtime

PROGRAM = """
(define-input x 0.0)
(define-input n 0)
(define-signal lo (min x 3))
(define-signal hi (max 3 x))
(define-signal mixed (min x n))
(define-signal exact (min n 3))
(define-signal three (max x n 1))
(define-signal c (clamp x -1 1.5))
(define-signal cn (clamp n 0 2))
(define-signal cx (clamp x n 2.0))
(define-signal counted (min cycle 3))
(define-signal pick (if (< x 1) x 2.0))
(define-signal neg (not (< x 1)))
"""

INPUTS = [(0.5, 0), (3, 5), (-2.0, -1), (1.5, 2), (math.inf, 7), (-math.inf, -3), (3.0, 3)]


def expected(x: float, n: int) -> dict:
    """What SPEC says, written with Scheme's contagion: inexact if any argument is."""

    def inexact_if(r, *xs):
        return float(r) if any(type(v) is float for v in xs) else r

    return {
        "lo": inexact_if(min(x, 3), x, 3),
        "hi": inexact_if(max(3, x), 3, x),
        "mixed": inexact_if(min(x, n), x, n),
        "exact": min(n, 3),
        "three": inexact_if(max(x, n, 1), x, n, 1),
        "c": inexact_if(min(max(x, -1), 1.5), x, 1.5),
        "cn": min(max(n, 0), 2),
        "cx": inexact_if(min(max(x, n), 2.0), x, 2.0),
        "pick": x if x < 1 else 2.0,
        "neg": not (x < 1),
    }


def test_known_types_give_the_general_codes_values_with_the_same_exactness():
    rt = Runtime()
    rt.eval(PROGRAM)
    for cycle, (x, n) in enumerate(INPUTS):
        rt.set_input("x", x)
        rt.set_input("n", n)
        rt.step()
        assert rt.value("counted") == min(cycle, 3) and type(rt.value("counted")) is int
        for name, want in expected(float(x), n).items():
            got = rt.value(name)
            assert got == want and type(got) is type(want), (name, x, n, got, want)


def test_plain_python_where_the_types_are_known():
    rt = Runtime()
    rt.eval(PROGRAM)
    lines = {name: rt.generated_source(name) for name in ("lo", "c", "pick", "neg", "counted")}
    assert "__min" not in lines["lo"] and " < " in lines["lo"]
    assert "float(" not in lines["c"] and "__m" not in lines["c"]
    assert "is not False" not in lines["pick"] and "is False" not in lines["neg"]
    assert "__min" not in lines["counted"] and "float(" not in lines["counted"]
    # an input of unknown exactness keeps the general code
    rt.eval("(define-input u 0)\n(define-signal g (min u x))")
    assert "__min" in rt.generated_source("g")


def test_an_exact_number_given_to_a_float_input_becomes_a_float():
    rt = Runtime()
    rt.eval("(define-input x 0.0)\n(define-signal y (min x 5))")
    rt.set_input("x", 7)
    rt.step()
    assert (repr(rt.value("x")), repr(rt.value("y"))) == ("7.0", "5.0")
    rt.eval("(define-input v (make-vector 2 0.0))\n(define-signal m (vector-min v))")
    rt.set_input("v", [3, 4])
    rt.step()
    assert repr(rt.value("m")) == "3.0"
    # an exact default takes an inexact number as it is: only "a number" is known
    rt.eval("(define-input k 0)\n(define-signal j (min k 1))")
    rt.set_input("k", 0.5)
    rt.step()
    assert repr(rt.value("j")) == "0.5"
    rt.set_input("k", 3)
    rt.step()
    assert repr(rt.value("j")) == "1"


def test_a_float_state_element_stays_a_float_across_a_relink():
    # the committed value of an exact previous is kept by a relink that makes its
    # initial value inexact: it becomes inexact, as an input does, so the new code's
    # plain min over floats is right in the first cycle after the relink
    rt = Runtime()
    rt.eval("(define-signal p (previous cycle 0))\n(define-signal m (min p 10))")
    rt.step(3)
    rt.eval("(define-signal p (previous (* 1.0 cycle) 0.0))")
    rt.step()
    assert repr(rt.value("p")) == "2.0" and repr(rt.value("m")) == "2.0"


@pytest.mark.parametrize("x", [0.25, 2.5, -7.0])
def test_a_feedback_loop_through_previous_keeps_its_float_fact(x):
    rt = Runtime()
    rt.eval(f"""
(define-signal acc)
(define-signal acc (previous (min (+ acc {x!r}) 4) 0.0))""")
    want = 0.0
    for _ in range(6):
        rt.step()
        assert rt.value("acc") == want and type(rt.value("acc")) is float
        want = float(min(want + x, 4))
    assert "__min" not in rt.generated_source("acc")


def test_a_reduction_of_a_float_input_gives_numpys_answer_zeros_and_infinities_too():
    import numpy as np

    rt = Runtime()
    rt.eval("""(define-input v (make-vector 4 0.0))
(define-signal lo (vector-min v))
(define-signal hi (vector-max (vector-region v 1 3)))""")
    assert ".tolist()" in rt.generated_source("lo")
    cases = [
        [0.0, -0.0, 1.0, 2.0],
        [-0.0, 0.0, -0.0, 0.0],
        [3.5, math.inf, -math.inf, 0.0],
        [1.0, 2.0, 2.0, -0.0],
        [-5.0, 7.25, 1e300, -1e-300],
    ]
    for v in cases:
        rt.set_input("v", v)
        rt.step()
        a = np.array(v)
        for name, want in (("lo", float(a.min())), ("hi", float(a[1:4].max()))):
            got = rt.value(name)
            assert got == want and math.copysign(1, got) == math.copysign(1, want), (name, v)


def _random_program(rng) -> str:
    """Scalar signals over float and exact inputs, constants and clocks, with the
    operators whose code depends on the types (contagion, ties, zeros' signs)."""
    names = ["f", "g", "n", "cycle", "time", "p"]
    consts = ["0", "1", "-2", "3", "0.0", "-0.0", "2.5", "-1.5", "+inf.0"]
    lines = [
        "(define-input f 0.0)",
        "(define-input g -1.0)",
        "(define-input n 0)",
        "(define-signal p)",
    ]

    def arg() -> str:
        return rng.choice(names + consts) if rng.random() < 0.8 else rng.choice(consts)

    for k in range(30):
        op = rng.choice(["+", "-", "*", "min", "max", "clamp", "abs", "if", "not", "<", "="])
        if op == "clamp":
            lo, hi = sorted(rng.sample([-3, -1.5, 0, 0.0, 2, 4.5], 2), key=float)
            e = f"(clamp {arg()} {lo} {hi})"
        elif op == "abs":
            e = f"(abs {arg()})"
        elif op == "if":
            e = f"(if (< {arg()} {arg()}) {arg()} {arg()})"
        elif op == "not":
            e = f"(not (> {arg()} {arg()}))"
        elif op in ("min", "max") and rng.random() < 0.3:
            e = f"({op} {arg()} {arg()} {arg()})"
        else:
            e = f"({op} {arg()} {arg()})"
        lines.append(f"(define-signal s{k} {e})")
        if op not in ("<", "=", "not"):
            names.append(f"s{k}")
    lines.append(f"(define-signal p (previous (min {names[-1]} 100.0) 0.0))")
    return "\n".join(lines)


def _trace(text: str, readings: list) -> list:
    rt = Runtime(dt=0.25)
    rt.eval(text)
    out = []
    for f, g, n in readings:
        rt.set_input("f", f)
        rt.set_input("g", g)
        rt.set_input("n", n)
        rt.step()
        row = []
        for name in sorted(rt.names()):
            v = rt.value(name)
            row.append((name, repr(v), math.copysign(1, v) if type(v) is float else None))
        out.append(row)
    return out


@pytest.mark.slow  # a long computation: in CI, not in the fast tier
def test_random_programs_give_the_general_codes_values_exactly(monkeypatch):
    """Against the same programs with every type fact unknown (today's general code):
    the same values, exactness and signs of zeros, cycle by cycle."""
    import random

    from grl.compiler import certain

    rng = random.Random(1414)
    readings = [
        (
            rng.choice([0.0, -0.0, 1.5, -2.0, 3, math.inf, -math.inf, 7.25]),
            rng.choice([-1.0, 0.0, 2.5, -0.0, 4]),
            rng.choice([0, 1, -3, 2.5, 5, -0.0]),
        )
        for _ in range(8)
    ]
    programs = [_random_program(rng) for _ in range(25)]
    typed = [_trace(p, readings) for p in programs]

    def unknown(nodes):
        for n in nodes:
            n.certain = None

    monkeypatch.setattr(certain, "infer", unknown)
    for p, want in zip(programs, typed):
        assert _trace(p, readings) == want, p
