"""SPEC §8.1 accumulators: contributions from two files and from a later eval,
gathered in priority order (highest first) at every link, as transactions."""

import pytest

from grl import Runtime
from grl.errors import GrlError, LinkError

BASE = """
(define-input x 0.0)
(define-accumulator drive behavior-or)
(define-signal avoid (behavior (> x 5) 'avoid))
(contribute! drive avoid 10)
"""

MORE = """
(define-signal wander (behavior #t 'wander))
(contribute! drive wander 1)
(define-signal escape (behavior (> x 2) 'escape))
(contribute! drive escape 5)
"""


@pytest.fixture
def rt(tmp_path):
    (tmp_path / "base.grl").write_text(BASE)
    (tmp_path / "more.grl").write_text(MORE)
    rt = Runtime()
    rt.load(str(tmp_path / "base.grl"))
    rt.load(str(tmp_path / "more.grl"))
    rt.dir = tmp_path
    return rt


def motor(rt: Runtime, x: float) -> str:
    rt.set_input("x", x)
    rt.step()
    return rt.value("drive")["motor-vector"].name


def test_one_file_alone():
    rt = Runtime()
    rt.eval(BASE)
    rt.step()
    assert repr(rt.value("drive")) == "(behavior #f avoid)"


def test_fed_from_two_files(rt):
    assert [motor(rt, x) for x in (0.0, 3.0, 6.0)] == ["wander", "escape", "avoid"]


def test_contribution_added_later_takes_effect_next_cycle(rt):
    assert motor(rt, 1.5) == "wander"
    rt.eval("(define-signal spin (behavior (> x 1) 'spin)) (contribute! drive spin 7)")
    assert [motor(rt, x) for x in (0.0, 1.5, 3.0, 6.0)] == ["wander", "spin", "spin", "avoid"]


def test_contributing_a_named_behavior_again_moves_it(rt):
    rt.eval("(contribute! drive wander 100)")  # wander now outranks everything
    assert motor(rt, 6.0) == "wander"
    rt.load(str(rt.dir / "more.grl"))  # reloading puts it back at 1
    assert [motor(rt, x) for x in (0.0, 3.0, 6.0)] == ["wander", "escape", "avoid"]


def test_reloading_a_file_contributes_named_behaviors_once(tmp_path):
    (tmp_path / "push.grl").write_text(
        "(define-signal forward (behavior 1 (rt-vector 0 100)))\n(contribute! push forward 1)\n"
    )
    rt = Runtime()
    rt.eval("(define-accumulator push behavior-+)")
    for _ in range(3):
        rt.load(str(tmp_path / "push.grl"))
        rt.step()
        assert repr(rt.value("push")) == "(behavior 1 (rt-vector 0 100))"


def test_equal_priorities_keep_the_order_they_were_made(rt):
    rt.eval("(define-signal first (behavior (> x 8) 'first)) (contribute! drive first 10)")
    assert motor(rt, 9.0) == "avoid"  # avoid contributed at 10 before first


def test_redefining_the_combiner_keeps_the_contributions(rt):
    rt.eval("(define-accumulator drive behavior-max)")
    # all binary, all active at x = 6: a tie, the highest priority (avoid) first
    assert motor(rt, 6.0) == "avoid"
    rt.eval("(define-accumulator drive (lambda bs (behavior-or (car (reverse bs)))))")
    assert motor(rt, 6.0) == "wander"  # the lowest priority alone


def test_a_rejected_contribution_is_taken_back(rt):
    with pytest.raises(
        LinkError,
        match="motor vectors do not agree: the contribution at "
        "<eval>:2:3's is a scalar, avoid's is a symbol",
    ):
        rt.eval("\n  (contribute! drive (behavior #t 5) 30)")
    assert motor(rt, 6.0) == "avoid"
    rt.eval("(contribute! drive (behavior (> x 9) 'stop) 30)")
    assert [motor(rt, x) for x in (6.0, 10.0)] == ["avoid", "stop"]


def test_graded_sum_accumulator():
    rt = Runtime()
    rt.eval("""
        (define-input k 1.0)
        (define-accumulator push behavior-+)
        (contribute! push (behavior k (rt-vector 1 0)) 1)
        (contribute! push (behavior 0.5 (rt-vector 0 10)) 2)
    """)
    rt.step()
    assert repr(rt.value("push")) == "(behavior 1.5 (rt-vector 1.0 5.0))"
    rt.eval("(contribute! push (behavior #t (rt-vector 0 1)) 3)")
    rt.set_input("k", 2.0)
    rt.step()
    assert repr(rt.value("push")) == "(behavior 3.5 (rt-vector 2.0 6.0))"


def test_no_contributions_yet_is_inactive():
    rt = Runtime()
    rt.eval("(define-accumulator drive behavior-or)")
    rt.step()
    assert repr(rt.value("drive")) == "(behavior #f 0)"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("(define-accumulator a 5)", "the combiner must be a procedure"),
        ("(define-accumulator 5 behavior-or)", "define-accumulator"),
        (
            "(define-accumulator a behavior-or) (contribute! a (behavior #t 1) 'high)",
            "the priority must be a number",
        ),
        ("(define-signal s 1) (contribute! s (behavior #t 1) 1)", "expected an accumulator"),
        (
            "(define-accumulator a (lambda (b) b)) (contribute! a (behavior #t 1) 1) "
            "(contribute! a (behavior #t 2) 2)",
            "accumulator a",
        ),
    ],
)
def test_errors(text, message):
    rt = Runtime()
    with pytest.raises(GrlError, match=message):
        rt.eval(text)
