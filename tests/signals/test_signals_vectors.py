"""SPEC §5: vector signals: element-wise lifting with scalar broadcast, the reducers,
regions, `(vector s ...)`, and shape clashes refused at link time."""

from __future__ import annotations

import numpy as np
import pytest

from grl import Runtime
from grl.errors import LinkError

SONAR = [100.0 * i for i in range(16)]  # element i is 100 * i


def values_of(src: str, sonar: list[float] = SONAR) -> Runtime:
    rt = Runtime()
    rt.eval("(define-input sonar (make-vector 16 3000.0))\n" + src)
    rt.set_input("sonar", sonar)
    rt.step()
    return rt


def as_list(x: object) -> object:
    return x.tolist() if isinstance(x, np.ndarray) else x


@pytest.mark.parametrize(
    ("expr", "expected"),
    [
        ("(vector-region-circular sonar 15 3)", [1500.0, 0.0, 100.0]),
        ("(vector-region-circular sonar 14 5)", [1400.0, 1500.0, 0.0, 100.0, 200.0]),
        ("(vector-region-circular sonar 0 2)", [0.0, 100.0]),
        ("(vector-region sonar 2 3)", [200.0, 300.0, 400.0]),
        ("(vector-min-region sonar 4 3)", 400.0),
        ("(vector-min sonar)", 0.0),
        ("(vector-max sonar)", 1500.0),
        ("(vector-arg-min sonar)", 0),
        ("(vector-arg-max sonar)", 15),
        ("(vector-ref sonar 3)", 300.0),
        ("(vector-length sonar)", 16),
        ("(vector-reduce + 0 sonar)", sum(SONAR)),
        ("(vector-reduce max -1 sonar)", 1500.0),
        ("(vector-reduce (lambda (acc x) (+ (* acc 2) (if (> x 1000) 1 0))) 0 sonar)", 0b11111),
        ("(vector-min (vector-region-circular sonar 15 3))", 0.0),
        ("(* 2 sonar)", [200.0 * i for i in range(16)]),
        ("(- sonar 100)", [100.0 * i - 100 for i in range(16)]),
        ("(+ sonar sonar)", [200.0 * i for i in range(16)]),
        ("(max sonar 700)", [max(100.0 * i, 700) for i in range(16)]),
        ("(< sonar 500)", [i < 5 for i in range(16)]),
        ("(not (< sonar 500))", [i >= 5 for i in range(16)]),
        ("(vector-ref (< sonar 500) 4)", True),
        ("(if (< sonar 500) 1.0 0.0)", [1.0 if i < 5 else 0.0 for i in range(16)]),
        ("(clamp sonar 200 300)", [min(max(100.0 * i, 200), 300) for i in range(16)]),
    ],
)
def test_vector_operation(expr, expected):
    got = values_of(f"(define-signal out {expr})").value("out")
    assert as_list(got) == expected


def test_comparison_over_a_vector_is_a_vector_of_booleans():
    got = values_of("(define-signal close (< sonar 500))").value("close")
    assert isinstance(got, np.ndarray) and got.dtype == bool and got.shape == (16,)


def test_arg_min_and_arg_max_give_the_first_extreme():
    got = values_of(
        "(define-signal lo (vector-arg-min sonar))\n(define-signal hi (vector-arg-max sonar))",
        sonar=[5.0, 1.0, 9.0, 1.0, 9.0] + [3.0] * 11,
    )
    assert (got.value("lo"), got.value("hi")) == (1, 2)


def test_element_wise_primitive_without_inline_code_gives_a_plain_array():
    rt = Runtime()
    rt.eval(
        "(define-input iv (vector 1 2 3))\n(define-signal o (odd? iv))\n(define-signal r (remainder iv 2))"
    )
    rt.step()
    assert rt.value("o").tolist() == [True, False, True] and rt.value("o").dtype == bool
    assert rt.value("r").tolist() == [1, 0, 1] and rt.value("r").dtype.kind == "i"


def test_vector_of_signals_builds_a_vector_signal():
    rt = Runtime()
    rt.eval("(define-signal v (vector cycle (* 2 cycle) 7))\n(define-signal n (vector-length v))")
    t = rt.trace(["v"])
    rt.step(3)
    assert [as_list(v) for v in t.column("v")] == [[0, 0, 7], [1, 2, 7], [2, 4, 7]]
    assert rt.value("n") == 3


def test_vector_ops_on_scheme_vectors_compute_at_compile_time():
    rt = Runtime()
    assert rt.eval("(vector-region-circular (vector 1 2 3 4) 3 2)") == [4, 1]
    assert rt.eval("(vector-arg-max (vector 1 5 5 2))") == 1
    assert rt.eval("(vector-reduce + 0 (vector 1 2 3))") == 6


def test_vectors_of_different_lengths_are_a_link_error_naming_both():
    rt = Runtime()
    with pytest.raises(LinkError) as e:
        rt.eval(
            "\n(define-input front (make-vector 16 0.0))\n(define-input rear (make-vector 8 0.0))\n"
            "(define-signal both (+ front rear))"
        )
    msg = e.value.sentence()
    assert "front" in msg and "rear" in msg and "16" in msg and "8" in msg
    assert e.value.span.line == 4
    assert "both" not in rt.table.cells and "front" not in rt.table.cells


def test_a_reducer_of_a_scalar_is_a_link_error():
    with pytest.raises(LinkError, match="vector-min: expected a vector signal"):
        Runtime().eval("(define-signal m (vector-min cycle))")


@pytest.mark.parametrize(
    ("src", "words"),
    [
        (
            "(define-signal r (vector-region sonar 14 3))",
            ["vector-region", "14 to 16", "sonar", "16"],
        ),
        ("(define-signal r (vector-ref sonar 16))", ["vector-ref", "16", "sonar"]),
        ("(define-signal r (vector-ref sonar -1))", ["vector-ref", "-1"]),
        ("(define-signal r (vector-min-region sonar 15 2))", ["vector-min-region", "15 to 16"]),
        ("(define-signal r (vector-region-circular sonar 0 cycle))", ["length must be a constant"]),
        ("(define-signal r (vector sonar 1))", ["vector", "sonar", "itself a vector"]),
        (
            "(define-signal r (vector cycle (odd? cycle)))",
            ["vector", "type clash", "bool", "number"],
        ),
        ("(define-signal r (+ 1 (vector-ref (< sonar 5) 0)))", ["+", "bool"]),
    ],
)
def test_vector_misuse_is_a_link_error(src, words):
    with pytest.raises(LinkError) as e:
        Runtime().eval("(define-input sonar (make-vector 16 3000.0))\n" + src)
    for w in words:
        assert w in e.value.sentence()
    assert e.value.span.line == 2


def test_an_index_signal_out_of_range_is_a_run_error_not_a_wrap_around():
    from grl.errors import RunError

    rt = Runtime()
    rt.eval(
        "(define-input s (vector 1 2 3))\n(define-input i 0)\n(define-signal r (vector-ref s i))\n"
        "(define-signal g (vector-region s i 2))"
    )
    rt.step()
    assert (rt.value("r"), rt.value("g").tolist()) == (1, [1, 2])
    for bad in (-1, 2):
        rt.set_input("i", bad)
        with pytest.raises(RunError, match="out of range"):
            rt.step()
    assert rt.cycle == 1


def test_only_false_is_false_element_wise_too():
    # Scheme's truth: 0 is true, so a numeric vector as a test is all true
    rt = Runtime()
    rt.eval(
        "(define-input s (vector 0 7 9))\n(define-signal n (not s))\n(define-signal w (if s 1 2))\n"
        "(define-signal l (latch s s (vector 5 5 5)))\n(define-signal r (rising-edge s))"
    )
    rt.step()
    assert rt.value("n").tolist() == [False, False, False]
    assert rt.value("w").tolist() == [1, 1, 1]
    assert rt.value("l").tolist() == [0, 7, 9]
    assert rt.value("r").tolist() == [True, True, True]


def test_a_scalar_arm_of_a_vector_multiplexer_is_broadcast():
    rt = Runtime()
    rt.eval(
        "(define-signal x (if (odd? cycle) (vector 1 2) 3))\n(define-signal n (vector-length x))"
    )
    t = rt.trace(["x"])
    rt.step(2)
    assert [v.tolist() for v in t.column("x")] == [[3, 3], [1, 2]]
