"""SPEC §8.3 and §4: the errors of actions and plans, each with its source location,
and a rejected transaction leaving the running plans as they were."""

from __future__ import annotations

import pytest
from plans_helpers import F, T, steps

from grl import Runtime
from grl.errors import CycleError, GrlError, LinkError, SchemeError


def error_of(src: str, rt: Runtime | None = None) -> GrlError:
    rt = rt if rt is not None else Runtime()
    with pytest.raises(GrlError) as info:
        rt.eval(src)
    return info.value


def where(e: GrlError) -> tuple[int, int]:
    assert e.span is not None, f"no location: {e}"
    return e.span.line, e.span.col


@pytest.mark.parametrize(
    "src, kind, message, line, col",
    [
        # a call of something that is neither action nor plan: at the call
        (
            """
(define-signal s 1)
(define-plan (p)
  (s))""",
            LinkError,
            "s is a signal, not an action or plan",
            4,
            3,
        ),
        (
            """
(define-register reg 0)
(define-plan (p)
  (start (reg)))""",
            LinkError,
            "reg is a register, not an action or plan",
            4,
            3,
        ),
        (
            """
(define-plan (p)
  (wait #t)
  (q))""",
            LinkError,
            "q is not defined",
            4,
            3,
        ),
        (
            """
(define-input s 0)
(define-plan (p)
  (stop s))""",
            LinkError,
            "s is a input, not an action or plan",
            4,
            3,
        ),
        (
            """
(define-signal s 1)
(define-plan (p)
     (wait-action s))""",
            LinkError,
            "s is a signal, not an action or plan",
            4,
            6,
        ),
        # wrong number of arguments: at the call
        (
            """
(define-action (a (x 0)) x)
(define-plan (p)
  (a 1 2))""",
            LinkError,
            "p: a takes 1 argument, given 2",
            4,
            3,
        ),
        (
            """
(define-plan (q (x 0) (y 0)) (wait #t))
(define-plan (p)
  (start (q 1)))""",
            LinkError,
            "p: q takes 2 arguments, given 1",
            4,
            3,
        ),
        # set! of a non-register: at the set!
        (
            """
(define-signal s 1)
(define-plan (p)
  (set! s 2))""",
            LinkError,
            "set!: s is not a register",
            4,
            3,
        ),
        (
            """
(define-plan (p)
  (set! nowhere 2))""",
            LinkError,
            "set!: nowhere is not a register",
            3,
            3,
        ),
        # a reserved form name as an action or plan name: at the definition
        (
            """
(define-action (wait) 0)""",
            SchemeError,
            "wait is a plan form and cannot name",
            2,
            1,
        ),
        (
            """
(define-action (sleep (ms 0)) 0)""",
            SchemeError,
            "sleep is a plan form",
            2,
            1,
        ),
        (
            """
(define-plan (while) (wait #t))""",
            SchemeError,
            "while is a plan form",
            2,
            1,
        ),
        (
            """
(define-signal set! (action 0))""",
            LinkError,
            "set! is a plan form and cannot name an action",
            2,
            1,
        ),
        (
            """
(define-signal stop (plan (wait #t)))""",
            LinkError,
            "stop is a plan form and cannot name a plan",
            2,
            1,
        ),
        # recursion: at the call that closes the loop
        (
            """
(define-plan (p)
  (wait #t)
  (p))""",
            CycleError,
            "recursive plans (p calls itself): p -> p",
            4,
            3,
        ),
        (
            """
(define-plan (p) (q))
(define-plan (q)
  (p))""",
            CycleError,
            "recursive plans (mutual recursion): q -> p -> q",
            4,
            3,
        ),
        (
            """
(define-plan (p) (q))
(define-plan (q) (while #t (r)))
(define-plan (r) (if #t (p)))""",
            CycleError,
            "r -> p -> q -> r",
            4,
            25,
        ),
        # a write of the wrong type or shape: a register's type is its initial value's
        (
            """
(define-register r 0)
(define-plan (p)
  (set! r #t))""",
            LinkError,
            "p: type clash: #t is a boolean but r holds a number",
            4,
            3,
        ),
        (
            """
(define-action (go (v (vector 0 0))) v)
(define-plan (p)
  (go 5))""",
            LinkError,
            "5 is a number but go arg v holds a vector of 2 numbers",
            4,
            3,
        ),
        (
            """
(define-register r 0)
(define-plan (p)
  (let ((b #t))
    (set! r b)))""",
            LinkError,
            "b is a boolean but r holds a number",
            5,
            5,
        ),
        (
            """
(define-plan (p)
  (sleep #t))""",
            LinkError,
            "sleep: the duration #t is a boolean, not a number",
            3,
            3,
        ),
        # a group where a plan needs a value, a type error in a plan's signal: at the form
        (
            """
(define-action (a) 0)
(define-plan (p)
  (wait a))""",
            LinkError,
            "a plan tests or passes a behavior, which is a group",
            4,
            3,
        ),
        (
            """
(define-register r 0)
(define-plan (p)
  (set! r (rt-vector 1 2)))""",
            LinkError,
            "passes an rt-vector, which is a group",
            4,
            3,
        ),
        (
            """
(define-plan (p)
  (wait #t)
  (wait (vector-ref cycle 0)))""",
            LinkError,
            "vector-ref: expected a vector signal",
            4,
            3,
        ),
        # running? of something else: at the definition using it
        (
            """
(define-signal s 1)
(define-signal t (running? s))""",
            LinkError,
            "running?: s is not an action or plan",
            3,
            1,
        ),
        # a malformed plan form: at the form
        (
            """
(define-plan (p)
  (sleep))""",
            SchemeError,
            "sleep: bad syntax in plan",
            3,
            3,
        ),
        (
            """
(define-plan (p)
  (if))""",
            SchemeError,
            "if: bad syntax in plan",
            3,
            3,
        ),
        (
            """
(define-plan (p)
  42)""",
            SchemeError,
            "plan form expected, got 42: a plan body is made of",
            3,
            3,
        ),
        (
            """
(define-action (a)
  (stop-when #t) 0)""",
            SchemeError,
            "unknown clause 'stop-when'",
            3,
            3,
        ),
    ],
)
def test_each_error_names_its_cause_and_location(src, kind, message, line, col):
    e = error_of(src)
    assert isinstance(e, kind)
    assert message in e.sentence()
    assert where(e) == (line, col)


def test_a_plan_may_start_itself_that_is_not_recursion():
    # (start (p)) does not wait: no stack, so not refused; p loops via its trigger
    rt = Runtime()
    rt.eval("""
(define-register n 0)
(define-plan (p) (set! n (+ n 1)) (start (p)))
(start (p))""")
    t = steps(rt, ["p", "n"], 6)
    # 0 n := 1; 1 (start (p)), the last state: p's start beats its own completion;
    # 2 entry again: n := 2; ...
    assert t["p"] == [T] * 6
    assert t["n"] == [0, 1, 1, 2, 2, 3]


def test_recursion_introduced_by_a_redefinition_is_refused_and_the_old_plans_run_on():
    rt = Runtime()
    rt.eval("""
(define-register r 0)
(define-plan (q) (while #t (set! r (+ r 1))))
(define-plan (p) (q))
(start (p))""")
    before = steps(rt, ["p", "q", "r"], 4)
    assert before["r"] == [0, 0, 0, 1]
    e = error_of("\n(define-plan (q)\n  (set! r 0)\n  (p))", rt)
    assert isinstance(e, CycleError)
    assert "q -> p -> q" in e.sentence()
    assert where(e) == (4, 3)  # the new call that closes the loop
    assert rt.table.cells["q"].definition.steps[0].kind == "while"  # the old q is back
    after = steps(rt, ["p", "q", "r"], 4)
    assert after["p"] == [T, T, T, T]
    assert after["q"] == [T, T, T, T]
    assert after["r"] == [1, 2, 2, 3]  # the old q goes on counting


def test_a_rejected_redefinition_of_an_action_keeps_the_old_one_running():
    rt = Runtime()
    rt.eval("""
(define-action (a (x 0)) x)
(define-signal mv (motor-vector a))
(define-plan (p) (a 3))
(start (p))""")
    steps(rt, ["mv"], 3)
    e = error_of("(define-action (a (x 0) (y 0)) (+ x y))", rt)  # p calls a with 1
    assert "a takes 2 arguments, given 1" in e.sentence()
    assert where(e) == (4, 18)  # the call in p
    t = steps(rt, ["p", "mv"], 2)
    assert t["p"] == [T, T]
    assert t["mv"] == [3, 3]


def test_a_rejected_transaction_does_not_carry_out_its_top_level_start():
    rt = Runtime()
    rt.eval("(define-register r 0)\n(define-plan (p) (set! r 1))")
    error_of("(start (p))\n(define-plan (q) (nothing))", rt)
    t = steps(rt, ["p", "r"], 2)
    assert t["p"] == [F, F]
    assert t["r"] == [0, 0]


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda rt: rt.start("p", 1), "start: p takes 0 arguments, given 1"),
        (lambda rt: rt.start("b", True), "start: b arg x holds a number, given a bool"),
        (lambda rt: rt.start("b", [1, 2]), "start: b arg x holds a number, given a number vector"),
        (lambda rt: rt.start("nothing"), "nothing is not an action or plan"),
        (lambda rt: rt.stop("r"), "r is not an action or plan"),
        (lambda rt: rt.running("r"), "r is not an action or plan"),
        (lambda rt: rt.plan_state("a"), "a is not a plan"),
    ],
)
def test_host_requests_of_the_wrong_thing_are_refused(call, message):
    rt = Runtime()
    rt.eval(
        "(define-register r 0)\n(define-action (a) 0)\n(define-plan (p) (set! r 1))\n"
        "(define-action (b (x 0)) x)"
    )
    with pytest.raises(GrlError, match=message):
        call(rt)
    assert steps(rt, ["p"], 1)["p"] == [F]


@pytest.mark.parametrize(
    "src, message, line, col",
    [
        (
            "\n(define-plan (p (x 0)) (wait #t))\n(start (p))",
            "start: p takes 1 argument, given 0",
            3,
            1,
        ),
        ("\n(start (nothing 1))", "nothing is not an action or plan", 2, 1),
        (
            "\n(define-plan (p) (wait #t))\n  (stop nothing)",
            "nothing is not an action or plan",
            3,
            3,
        ),
    ],
)
def test_top_level_start_and_stop_errors_are_located(src, message, line, col):
    e = error_of(src)
    assert message in e.sentence()
    assert where(e) == (line, col)
