"""SPEC §5: groups: component-wise arithmetic, define-group-type, accessors on a cell
that holds a group, and group values as the host sees them."""

from __future__ import annotations

import pytest

from grl import Runtime
from grl.errors import LinkError
from grl.signals.signal import GroupValue


def run(src: str, cycles: int = 1) -> Runtime:
    rt = Runtime()
    rt.eval(src)
    rt.step(cycles)
    return rt


@pytest.mark.parametrize(
    ("expr", "expected"),
    [
        ("(+ (rt-vector 1 2) (rt-vector 10 20))", ("rt-vector", (11, 22))),
        ("(* 2 (rt-vector 1.5 cycle))", ("rt-vector", (3.0, 4))),
        ("(- (xy-vector 5 5) 1)", ("xy-vector", (4, 4))),
        ("(+ (xy-vector cycle 1) (xy-vector 1 cycle) 100)", ("xy-vector", (103, 103))),
        ("(max (rt-vector 1 9) (rt-vector 5 5))", ("rt-vector", (5, 9))),
    ],
)
def test_lifted_arithmetic_is_component_wise_with_scalars_broadcast(expr, expected):
    rt = run(f"(define-signal g {expr})", cycles=3)  # the last cycle is cycle 2
    g = rt.value("g")
    assert isinstance(g, GroupValue)
    assert (g.type_name, g.values) == expected


def test_define_group_type_gives_constructor_accessors_and_predicate():
    rt = run(
        """
(define-group-type pose x y heading)
(define-signal p (pose cycle (* 2 cycle) 0.5))
(define-signal px (pose-x p))
(define-signal py (pose-y p))
(define-signal sum (+ (pose-heading p) 1))""",
        cycles=4,
    )
    assert rt.value("p") == GroupValue("pose", ("x", "y", "heading"), (3, 6, 0.5))
    assert rt.value("p")["y"] == 6
    assert (rt.value("px"), rt.value("py"), rt.value("sum")) == (3, 6, 1.5)
    assert rt.eval("(pose? (pose 1 2 3))") is True
    assert rt.eval("(pose? (rt-vector 1 2))") is False
    assert rt.eval("(pose? 5)") is False


def test_accessor_on_a_cell_holding_a_group_is_resolved_at_link_time():
    # rot is built from the cell base, so it follows base's redefinition
    rt = Runtime()
    rt.eval(
        "(define-signal base (rt-vector 0.8 0.0))\n(define-signal rot (rt-vector-rotation base))"
    )
    rt.step()
    assert rt.value("rot") == 0.8
    rt.eval("(define-signal base (rt-vector (* 2 cycle) 1.0))")
    rt.step()
    assert rt.value("rot") == 2


def test_accessor_of_the_wrong_group_type_through_a_cell_is_a_link_error():
    with pytest.raises(LinkError, match="rt-vector-rotation: base is xy-vector"):
        Runtime().eval(
            "\n(define-signal base (xy-vector 1 2))\n(define-signal r (rt-vector-rotation base))"
        )


def test_combining_groups_of_different_types_is_a_link_error():
    with pytest.raises(LinkError, match="cannot combine an rt-vector with an xy-vector"):
        Runtime().eval("(define-signal g (+ (rt-vector 1 cycle) (xy-vector 1 2)))")


def test_behavior_accessors():
    rt = run(
        """
(define-signal b (behavior (odd? cycle) (rt-vector 0.0 300.0)))
(define-signal a (activation-level b))
(define-signal m (motor-vector b))""",
        cycles=2,
    )
    assert rt.value("a") is True
    assert rt.value("m") == GroupValue("rt-vector", ("rotation", "translation"), (0.0, 300.0))
    assert rt.value("b")["motor-vector"] == rt.value("m")


def test_output_of_a_group_is_a_group_value_and_reaches_on_output():
    rt = Runtime()
    rt.eval("(define-output base (motor-vector (behavior #t (rt-vector 0.8 0.0))))")
    seen = []
    rt.on_output("base", seen.append)
    rt.step(2)
    assert isinstance(rt.value("base"), GroupValue)
    assert rt.value("base").type_name == "rt-vector"
    assert rt.value("base").values == (0.8, 0.0)
    assert seen == [rt.value("base")] * 2
    assert repr(rt.value("base")) == "(rt-vector 0.8 0.0)"


def test_a_group_cannot_be_a_state_element_input():
    with pytest.raises(LinkError, match="groups"):
        Runtime().eval("(define-signal p (previous (rt-vector 1 cycle) 0))")


def test_a_multiplexer_of_groups_is_one_per_field():
    rt = run("(define-signal x (if (odd? cycle) (rt-vector 1 2) (rt-vector 3 cycle)))", cycles=3)
    assert rt.value("x").values == (3, 2)
    rt.step()
    assert rt.value("x").values == (1, 2)


def test_a_group_as_the_test_of_if_is_a_link_error():
    with pytest.raises(LinkError, match="the test is a group"):
        Runtime().eval(
            "(define-signal x (if (= cycle 0) 1 2))\n(define-signal y (if (rt-vector cycle 1) 1 2))"
        )


def test_loading_a_group_type_again_keeps_groups_built_before_usable(tmp_path):
    src = tmp_path / "pose.grl"
    src.write_text("(define-group-type pose x y)\n(define-signal p (pose cycle 1))\n")
    rt = Runtime()
    rt.load(str(src))
    rt.eval("(define-signal q (pose 5 cycle))")  # built with the type of the first load
    rt.load(str(src))
    rt.eval("(define-signal qx (pose-x q))\n(define-signal qy (pose-y q))")
    rt.step(2)
    assert (rt.value("qx"), rt.value("qy")) == (5, 1)
