"""`(vector-reduce op init v)` with op the primitive +, *, min or max runs as numpy
(grl/compiler/support.py) and gives what the left fold of the Scheme procedure gives, to
the bit: checked against `(vector-reduce (lambda (a b) (op a b)) init v)`, which calls the
procedure for each element, in the same cycles of one program, on many vectors."""

from __future__ import annotations

import math
import random
import struct

import numpy as np
import pytest

from grl import Runtime
from grl.errors import RunError

OPS = ("+", "*", "min", "max")
SIZES = (5, 100)  # a short vector is folded in Python floats, a long one by numpy

# (name of the init input, name of the vector input or signal)
PAIRS = [("fi", "fv"), ("ni", "nv"), ("ni", "fv"), ("fi", "nv"), ("fi", "nanv"), ("ni", "ev")]


def program(n: int) -> str:
    lines = [
        f"(define-input fv (make-vector {n} 0.0))",
        f"(define-input nv (make-vector {n} 0))",
        "(define-input ev (make-vector 0 0))",
        "(define-input fi 0.0)",
        "(define-input ni 0)",
        "(define-signal nanv (- fv fv))",  # NaN where fv is infinite
    ]
    for k, op in enumerate(OPS):
        for init, v in PAIRS:
            lines.append(f"(define-signal r{k}-{init}-{v} (vector-reduce {op} {init} {v}))")
            lines.append(
                f"(define-signal f{k}-{init}-{v} "
                f"(vector-reduce (lambda (a b) ({op} a b)) {init} {v}))"
            )
    return "\n".join(lines)


def same(a: object, b: object) -> bool:
    """The same value to the bit: the type, and a float's sign of zero and NaN."""
    if type(a) is not type(b):
        return False
    if type(a) is float:
        return (a != a and b != b) or struct.pack("<d", a) == struct.pack("<d", b)
    return a == b


FLOATS = [0.0, -0.0, 1.0, -1.0, 0.1, 1e308, -1e308, 5e-324, math.inf, -math.inf, 1e16, 3.0]
INTS = [0, 1, -1, 2, 3, -7, (1 << 62) + 1, -(1 << 62), (1 << 63) - 1, -(1 << 63), 10**15]


def vectors(rng: random.Random, n: int):
    for _ in range(200):
        mode = rng.random()
        if mode < 0.3:  # special values, often repeated: zeros' signs, ties, infinities
            fv = [rng.choice(FLOATS) for _ in range(n)]
        elif mode < 0.6:  # cancellation: the order of the additions shows in the result
            fv = [rng.choice((1.0, -1.0)) * 10 ** rng.uniform(-20, 20) for _ in range(n)]
        else:
            fv = [rng.uniform(-2, 2) for _ in range(n)]
        if rng.random() < 0.5:
            nv = [rng.choice(INTS) for _ in range(n)]
        else:
            nv = [rng.randint(-3, 3) for _ in range(n)]
        fi = rng.choice([*FLOATS, rng.uniform(-5, 5)])
        ni = rng.choice([*INTS, 10**30])
        yield fv, nv, fi, ni


@pytest.mark.parametrize("n", SIZES)
def test_the_numpy_folds_give_the_left_fold_to_the_bit(n):
    rt = Runtime()
    rt.eval(program(n))
    source = rt.generated_source()
    for fold in ("__vsum(", "__vprod(", "__vmin(", "__vmax("):
        assert fold in source  # the primitives' folds run as numpy ...
    assert "__vreduce(" in source  # ... and the lambdas as the Scheme fold
    rng = random.Random(23)
    checked = 0
    for fv, nv, fi, ni in vectors(rng, n):
        rt.set_input("fv", np.array(fv))
        rt.set_input("nv", np.array(nv, dtype=np.int64))
        rt.set_input("fi", fi)
        rt.set_input("ni", ni)
        rt.step()
        for k, op in enumerate(OPS):
            for init, v in PAIRS:
                got, want = rt.value(f"r{k}-{init}-{v}"), rt.value(f"f{k}-{init}-{v}")
                assert same(got, want), (op, init, v, fv, nv, fi, ni, got, want)
                checked += 1
    assert checked == 200 * len(OPS) * len(PAIRS)


def test_exact_integers_stay_exact_beyond_64_bits():
    rt = Runtime()
    rt.eval(
        "(define-input nv (make-vector 3 0))\n"
        "(define-signal s (vector-reduce + 0 nv))\n"
        "(define-signal p (vector-reduce * 1 nv))"
    )
    big = (1 << 63) - 1
    rt.set_input("nv", [big, big, big])
    rt.step()
    assert rt.value("s") == 3 * big and type(rt.value("s")) is int
    assert rt.value("p") == big**3


def test_a_float_sum_is_the_left_fold_not_a_pairwise_sum():
    # 1.0 then 2**53 ones: a left fold never moves off 2**53 (each +1.0 rounds away),
    # where a pairwise sum of the ones first would not
    rt = Runtime()
    rt.eval(
        "(define-input v (make-vector 1000 1.0))\n(define-signal s (vector-reduce + 9007199254740992.0 v))"
    )
    rt.step()
    assert rt.value("s") == 2.0**53
    assert float(np.sum(np.concatenate(([2.0**53], np.ones(1000))))) != 2.0**53


@pytest.mark.parametrize(
    ("op", "want"),
    [("+", 7.0), ("*", -0.0), ("min", 0.0), ("max", 4.0)],
)
def test_the_fold_starts_from_init(op, want):
    rt = Runtime()
    rt.eval(
        f"(define-input v (vector 3.0 -0.0 0.0 4.0))\n(define-signal r (vector-reduce {op} 0 v))"
    )
    rt.step()
    assert same(rt.value("r"), want)


def test_an_empty_vector_gives_init_itself():
    rt = Runtime()
    rt.eval(
        "(define-input e (make-vector 0 0))\n(define-input i 5)\n"
        "(define-signal s (vector-reduce + i e))\n(define-signal m (vector-reduce min i e))"
    )
    rt.step()
    assert same(rt.value("s"), 5) and same(rt.value("m"), 5)


def test_another_procedure_named_plus_is_called_as_a_procedure():
    rt = Runtime()
    rt.eval(
        "(define-input v (vector 1 2 3))\n"
        "(define-signal r (let ((+ (lambda (a b) (- a b)))) (vector-reduce + 0 v)))"
    )
    rt.step()
    assert rt.value("r") == -6
    assert "__vsum" not in rt.generated_source()


def test_a_vector_of_booleans_fails_as_the_scheme_fold_does():
    rt = Runtime()
    rt.eval("(define-input b (vector #t #f))\n(define-signal r (vector-reduce + 0 b))")
    with pytest.raises(RunError) as e:
        rt.step()
    assert "computing r failed" in e.value.sentence() and "+" in e.value.sentence()
    assert rt.cycle == 0


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("init", ["#t", "'a"])
def test_an_init_of_another_type_is_the_scheme_folds_answer(op, init):
    # a boolean or a symbol as init: over an empty vector the fold is init itself, over
    # numbers the same error as the procedure's fold gives (the numpy fold defers to it)
    def run(proc: str, v: str) -> str:
        rt = Runtime()
        rt.eval(f"(define-input v {v})\n(define-signal r (vector-reduce {proc} {init} v))")
        try:
            rt.step()
        except RunError as e:
            return e.sentence()
        return repr(rt.value("r"))

    lam = f"(lambda (a b) ({op} a b))"
    for v in ("(make-vector 0 0.0)", "(vector 1.0 2.0)", "(vector 1 2)"):
        got, want = run(op, v), run(lam, v)
        assert got == want, (v, got, want)
    assert run(op, "(make-vector 0 0.0)") == ("True" if init == "#t" else "Symbol('a')")
