"""The run-time operators' table (grl/compiler/operators.py): every operator the
compiler infers or inlines is one entry, and an entry added from outside is a run-time
operator like the others (docs/architecture.md, "Adding a run-time operator")."""

from __future__ import annotations

import math

import pytest

from grl import Runtime
from grl.compiler import operators as ops
from grl.errors import GrlError, LinkError
from grl.scheme.primitives import PRIMITIVES, wrong_type


def hypot(x, y):
    for v in (x, y):
        if type(v) not in (int, float):
            raise wrong_type("hypot", "a real number", v)
    return math.hypot(x, y)


@pytest.fixture
def with_hypot():
    ops.add(
        ops.Operator(
            "hypot",
            (2, 2),
            ops.numeric("number"),
            lambda c: None if c.vec else f"__m.hypot({c.args[0]}, {c.args[1]})",
            compute=hypot,
        )
    )
    try:
        yield
    finally:
        ops.remove("hypot")


PROGRAM = """
(define-input x 3.0)
(define-input y 4.0)
(define-input v (vector 3.0 5.0))
(define-signal h (hypot x y))
(define-signal hv (hypot v (vector 4.0 12.0)))
(define-signal k (hypot 6 8))
(define-output out (+ h k))
"""


def test_an_added_operator_is_inferred_inlined_and_computed(with_hypot):
    rt = Runtime()
    rt.eval(PROGRAM, "hyp.grl")
    assert "s3 = __m.hypot(s0, s1)  # h  hyp.grl:5:1" in rt.generated_source()
    assert "__vmap(" in rt.generated_source("hv")  # over vectors: its compute, element-wise
    rt.step()
    assert rt.value("out") == 15.0 and rt.value("k") == 10.0
    assert rt.value("hv").tolist() == [5.0, 13.0]
    rt.set_input("x", 5.0)
    rt.set_input("y", 12.0)
    rt.step()
    assert rt.value("h") == 13.0
    assert rt.definitions()[3][:4] == ("h", "signal", "number", ())


def test_an_added_operator_s_inference_and_arity_are_checked(with_hypot):
    rt = Runtime()
    rt.eval("(define-input x 3.0)\n(define-input b #t)", "hyp.grl")
    with pytest.raises(LinkError) as e:
        rt.eval("(define-signal h (hypot x b))", "bad.grl")
    assert e.value.format().startswith("bad.grl:1:1: link error: hypot: type clash: b is a bool")
    with pytest.raises(GrlError, match="hypot"):
        rt.eval("(define-signal h (hypot x))", "bad.grl")
    with pytest.raises(GrlError, match="hypot: expected a real number"):
        rt.eval("(hypot 'a 1)", "bad.grl")  # constants: computed at once, its own check


def test_a_removed_operator_is_gone():
    ops.add(ops.Operator("hypot", (2, 2), ops.numeric("number"), compute=hypot))
    ops.remove("hypot")
    assert "hypot" not in ops.OPERATORS and "hypot" not in PRIMITIVES
    with pytest.raises(GrlError, match="hypot"):
        Runtime().eval("(define-input x 3.0)\n(define-signal h (hypot x x))")


def test_a_name_twice_is_refused():
    with pytest.raises(ValueError, match="already defined"):
        ops.add(ops.Operator("+", None, ops.numeric("number")))
    with pytest.raises(ValueError, match="already a Scheme procedure"):
        ops.add(ops.Operator("car", (1, 1), ops.numeric("number"), compute=hypot))
    assert "car" not in ops.OPERATORS


def test_every_primitive_the_compiler_inlines_is_an_entry():
    # the names of SPEC's run-time operators, each with its own inference
    for name in ("+", "sqrt", "clamp", "<", "not", "if", "vector-ref", "vector-reduce"):
        assert ops.OPERATORS[name].infer is not None
    assert ops.arity("vector-reduce") == (2, 2)  # the node: (init, vector), its fn aside
    assert ops.arity("+") == PRIMITIVES["+"].arity
