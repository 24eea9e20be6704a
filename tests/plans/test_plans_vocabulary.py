"""The plan vocabulary (grl/plans/vocabulary.py) takes a form added from outside.

`(repeat n form ...)` runs its forms n times. It is added here the way docs/plans.md
("Adding a plan form") shows, as one entry: its syntax, its states (a "do" state
arming a counter register, then a state kind of its own that tests and decrements
it) and its code; the test then runs a plan using it cycle by cycle against the
cost the entry documents, and the table is left as it was.
"""

from __future__ import annotations

import pytest
from plans_helpers import F, T, run

from grl import GrlError, Runtime
from grl.plans import vocabulary as v


def _repeat_step(ctx, span, n, body):
    counter = v.register(ctx, span, "repeat counter")
    return v.step("repeat", span, [n], body, [counter])


def _repeat_syntax(syntax):
    if not syntax.args:
        raise syntax.error("repeat: bad syntax in plan (expected (repeat n form ...))")
    return syntax.build(_repeat_step, syntax.args[0], syntax.steps(syntax.args[1:]))


def _repeat_states(builder, step, nxt, context):
    (counter,) = step.regs
    test = builder.new("repeat-test", "counting down", step.span, "repeat")
    test.own.append((counter, None))
    test.next = builder.seq(step.body, test.sid, "repeat")
    test.alt = nxt
    arm = builder.new("do", "counting", step.span, context)
    arm.own.append((counter, step.exprs[0]))
    arm.next = test.sid
    return arm.sid


def _repeat_test(emit, state):
    ((counter, _),) = state.own
    c = emit.code(counter)
    then = [emit.own(counter, f"{c} - 1"), *emit.goto(state.next)]
    return [f"if {c} > 0:", *v.indent(then), "else:", *v.indent(emit.goto(state.alt))]


REPEAT = v.PlanForm(
    "repeat",
    "(repeat n f ...)",
    _repeat_syntax,
    _repeat_states,
    "A: c := n -> T; T: if c > 0: c := c - 1 -> C[f ..., T] else -> next   2 + n (1 + body)",
    {"repeat-test": v.StateKind(_repeat_test)},
)


@pytest.fixture
def repeat():
    before = (list(v.FORMS), list(v.KINDS), v.table())
    with v.added(REPEAT):
        yield REPEAT
    assert (list(v.FORMS), list(v.KINDS), v.table()) == before


def test_repeat_costs_what_its_entry_says_cycle_by_cycle(repeat):
    # cycle  p executes                      r   p
    #   0    A: c := 3                       0   #t
    #   1    T: c = 3 > 0, c := 2             0   #t
    #   2    (set! r (+ r 1))                0   #t
    #   3    T: c = 2, c := 1                1   #t
    #   4    set!                            1   #t
    #   5    T: c = 1, c := 0                2   #t
    #   6    set!                            2   #t
    #   7    T: c = 0: done                  3   #t   2 + 3 (1 + 1) = 8 cycles
    #   8    idle                            3   #f
    t = run(
        """
(define-register r 0)
(define-plan (p) (repeat 3 (set! r (+ r 1))))
(start (p))""",
        ["r", "p"],
        10,
    )
    assert t["r"] == [0, 0, 0, 1, 1, 2, 2, 3, 3, 3]
    assert t["p"] == [T] * 8 + [F, F]
    assert "repeat" in v.RESERVED


def test_repeat_of_an_argument_with_a_longer_body_and_zero_times(repeat):
    # (repeat k (sleep 10) (set! r (+ r 1))) at dt 10 ms: body = 3 cycles (sleep 2, set! 1)
    # cycles 0-9: k = 2 times, 2 + 2 (1 + 3) = 10; r := 1 in cycle 4, r := 2 in cycle 8
    # cycles 10-11: (repeat 0 ...), 2 + 0 = 2, r unchanged; cycle 12: (set! done #t)
    rt = Runtime(dt=0.01)
    t = run(
        """
(define-register r 0)
(define-register done #f)
(define-plan (p (k 2))
  (repeat k (sleep 10) (set! r (+ r 1)))
  (repeat 0 (set! r 100))
  (set! done #t))
(start (p 2))""",
        ["r", "p", "done"],
        15,
        rt=rt,
    )
    assert t["p"] == [T] * 13 + [F, F]
    assert t["r"] == [0] * 5 + [1] * 4 + [2] * 6
    assert t["done"] == [F] * 13 + [T, T]


def test_the_plan_states_of_repeat_name_the_form(repeat):
    rt = Runtime()
    rt.eval("(define-register r 0)\n(define-plan (p) (repeat 2 (set! r (+ r 1))))\n(start (p))")
    seen = []
    for _ in range(4):
        rt.step()
        seen.append(rt.plan_state("p"))
    assert seen == [
        "p: counting down (repeat, line 2)",
        "p: setting r (repeat, line 2)",
        "p: counting down (repeat, line 2)",
        "p: setting r (repeat, line 2)",
    ]


def test_repeat_errors_are_located(repeat):
    rt = Runtime()
    with pytest.raises(GrlError) as e:
        rt.eval("(define-plan (p)\n  (repeat))", "bad.grl")
    assert "repeat: bad syntax in plan (expected (repeat n form ...))" in str(e.value)
    assert e.value.span.line == 2 and e.value.span.col == 3
    with pytest.raises(GrlError) as e:
        rt.eval("(define-action (repeat) 0)", "name.grl")
    assert "repeat is a plan form and cannot name an action or plan" in str(e.value)
    with pytest.raises(GrlError) as e:
        rt.eval("(define-plan (q) (repeat #t (wait #t)))\n(start (q))", "type.grl")
    assert "q: type clash" in str(e.value) and (e.value.span.line, e.value.span.col) == (1, 18)


def test_without_the_entry_repeat_is_a_call():
    rt = Runtime()
    with pytest.raises(GrlError) as e:
        rt.eval("(define-plan (p) (repeat 3))")
    assert "repeat is not defined: a plan can only call" in str(e.value)
    assert "repeat" not in v.RESERVED


def test_a_form_or_a_state_kind_is_added_once():
    with pytest.raises(ValueError, match="plan form sleep is already defined"):
        v.add(v.PlanForm("sleep", "(sleep)", _repeat_syntax, _repeat_states, ""))
    with pytest.raises(ValueError, match="state kind do is already defined"):
        v.add(v.PlanForm("again", "(again)", _repeat_syntax, _repeat_states, "", {"do": None}))
    assert "again" not in v.FORMS
