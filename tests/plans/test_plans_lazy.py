"""What a plan state alone reads is computed in that state (issue 14), and only then.

SPEC §7 computes every signal each cycle; a signal whose value only one plan state
uses is computed in the cycles that state runs, so it cannot fail a cycle where its
value is not used. What SPEC needs every cycle still is: a named signal (a host reads
it), what a state element reads (it advances every cycle), a lifted procedure (called
every cycle), a signal two states read. A failing signal still fails the cycle that
uses it, located at the signal, and nothing of that cycle is committed.
"""

from __future__ import annotations

import pytest
from plans_helpers import F, T, steps

from grl import Runtime
from grl.errors import RunError

PLAN = """
(define-input d 0)
(define-register r 0)
(define-plan (p) (wait (> cycle 2)) (set! r (quotient 6 d)))
(start (p))"""


def test_a_signal_only_one_state_reads_fails_only_in_the_cycle_that_uses_it():
    # cycle  p executes          (quotient 6 d), d = 0
    #  0-2   wait: cycle > 2?    not used: no error
    #  3     wait, moves on      not used
    #  4     (set! r ...)        used: the cycle fails, naming the quotient
    rt = Runtime()
    rt.eval(PLAN, "lazy.grl")
    t = steps(rt, ["p", "r"], 4)
    assert t["p"] == [T, T, T, T] and t["r"] == [0, 0, 0, 0]
    with pytest.raises(RunError) as info:
        rt.step()
    e = info.value
    assert rt.cycle == 4 and (e.span.line, e.span.col) == (4, 37)  # the set! it is read for
    assert "computing (quotient ...) in p failed: quotient: division by zero" in e.sentence()
    assert rt.plan_state("p") == "p: setting r (line 4)"  # nothing committed
    rt.set_input("d", 3)  # the same cycle runs again
    t = steps(rt, ["p", "r"], 2)
    assert t["p"] == [T, F] and t["r"] == [0, 2]


def program(q: str, reader: str = "") -> str:
    """A plan whose set! state reads q, defined by `q`, and whatever else `reader` adds."""
    return f"""
(define-input d 0)
(define-register r 0)
{q}
(define-plan (p) (wait (> cycle 2)) (set! r q))
(start (p))
{reader}"""


@pytest.mark.parametrize(
    "q, reader",
    [
        ("(define-signal q (quotient 6 d))", ""),  # named: a host may read it
        ("(define q (quotient 6 d))", "(define-signal was (previous q 0))"),  # advances
        ("(define q (quotient 6 d))", "(define-plan (p2) (set! r q))\n(start (p2))"),
    ],
    ids=["named", "read by a state element", "read by two states"],
)
def test_a_signal_also_read_elsewhere_fails_every_cycle(q, reader):
    rt = Runtime()
    rt.eval(program("(define q (quotient 6 d))"), "alone.grl")
    steps(rt, ["r"], 3)  # the control: read by one state only, it does not fail yet
    rt = Runtime()
    rt.eval(program(q, reader), "every.grl")
    with pytest.raises(RunError) as info:
        rt.step()
    assert rt.cycle == 0 and "quotient: division by zero" in info.value.sentence()


def test_a_lifted_procedure_is_called_every_cycle_even_if_one_state_reads_it():
    rt = Runtime()
    calls: list[int] = []
    rt.define("probe", lambda c: calls.append(c) or c)
    rt.eval("""
(define-register r 0)
(define-plan (p) (wait (> cycle 2)) (set! r ((lift probe) cycle)))
(start (p))""")
    t = steps(rt, ["r"], 6)
    assert calls == [0, 1, 2, 3, 4, 5]
    assert t["r"] == [0, 0, 0, 0, 0, 4]


def test_a_named_signal_a_state_writes_is_right_every_cycle_and_registers_keep_their_value():
    rt = Runtime()
    rt.eval("""
(define-register r 10)
(define-register untouched 7)
(define-signal next-r (+ r 1))
(define-plan (p) (while #t (set! r next-r) (sleep 20)))
(start (p))""")
    t = steps(rt, ["r", "next-r", "p"], 9)
    # test, set!, arm, sleep 20 ms (wait 2 cycles) = 5 cycles a round
    assert t["r"] == [10, 10, 11, 11, 11, 11, 11, 12, 12]
    assert t["next-r"] == [x + 1 for x in t["r"]]
    assert rt.value("untouched") == 7


def test_an_actions_terminate_when_is_computed_only_while_it_runs():
    # cycle  p executes              a's terminate-when (fails while d = 0)
    #  0-2   wait: cycle > 1?        not used: a is not running
    #  3     call: start a           not used
    #  4     wait for a              used: a runs, the cycle fails
    rt = Runtime()
    rt.eval(
        """
(define-input d 0)
(define-action (a) (terminate-when (> (quotient 6 d) 1)) 0)
(define-plan (p) (wait (> cycle 1)) (a))
(start (p))
(define-signal ra (running? a))""",
        "action.grl",
    )
    t = steps(rt, ["ra"], 4)
    assert t["ra"] == [F, F, F, F]
    with pytest.raises(RunError) as info:
        rt.step()
    assert rt.cycle == 4 and "quotient: division by zero" in info.value.sentence()
    rt.set_input("d", 2)  # 6 quotient 2 = 3 > 1: it terminates at once
    t = steps(rt, ["ra", "p"], 3)
    assert t["ra"] == [T, F, F] and t["p"] == [T, T, F]
