"""SPEC §8.1: a subsumption stack, avoid > escape > follow-wall > wander, checked
cycle by cycle while the inputs switch which behavior is in control.

    cycle  front  stuck  side   in control    base
    0      3000   #f     3000   wander        (rt-vector 0.0 300)
    1      3000   #f     600    follow-wall   (rt-vector 0.2 200)   graded: 0.25
    2      3000   #t     600    escape        (rt-vector -0.5 -100)
    3      200    #t     600    avoid         (rt-vector 1.0 0)
    4      200    #f     3000   avoid
    5      3000   #t     3000   escape
    6      3000   #f     400    follow-wall   (rt-vector -0.2 200)
    7      3000   #f     3000   wander
"""

import pytest

from grl import Runtime

BEHAVIORS = """
(define-signal avoid (behavior (< front 300) (rt-vector 1.0 0)))
(define-signal escape (behavior stuck (rt-vector -0.5 -100)))
(define-signal follow-wall
  (behavior (- 1 (/ side 800)) (rt-vector (/ (- side 500) 500) 200)))
(define-signal wander (behavior #t (rt-vector 0.0 300)))
"""

STACKS = {
    "behavior-or": "(behavior-or avoid escape follow-wall wander)",
    "suppress": "(suppress avoid (suppress escape (suppress follow-wall wander)))",
    "accumulator": None,
}

SCHEDULE = [  # (front, stuck, side), base
    ((3000, False, 3000), "(rt-vector 0.0 300)"),
    ((3000, False, 600), "(rt-vector 0.2 200)"),
    ((3000, True, 600), "(rt-vector -0.5 -100)"),
    ((200, True, 600), "(rt-vector 1.0 0)"),
    ((200, False, 3000), "(rt-vector 1.0 0)"),
    ((3000, True, 3000), "(rt-vector -0.5 -100)"),
    ((3000, False, 400), "(rt-vector -0.2 200)"),
    ((3000, False, 3000), "(rt-vector 0.0 300)"),
]
IN_CONTROL = [
    "wander",
    "follow-wall",
    "escape",
    "avoid",
    "avoid",
    "escape",
    "follow-wall",
    "wander",
]


def stack_source(kind: str) -> str:
    if STACKS[kind] is None:
        # the same stack gathered from contributions, in any order
        return (
            "(define-accumulator drive behavior-or)\n"
            "(contribute! drive wander 1)\n(contribute! drive avoid 4)\n"
            "(contribute! drive follow-wall 2)\n(contribute! drive escape 3)\n"
        )
    return f"(define-signal drive {STACKS[kind]})\n"


@pytest.mark.parametrize("kind", list(STACKS))
def test_stack_cycle_by_cycle(kind):
    rt = Runtime()
    rt.eval(
        "(define-input front 3000) (define-input stuck #f) (define-input side 3000)"
        + BEHAVIORS
        + stack_source(kind)
        + "(define-output base (motor-vector drive))"
    )
    seen = []
    rt.on_output("base", lambda v: seen.append(repr(v)))
    for cycle, ((front, stuck, side), base) in enumerate(SCHEDULE):
        rt.set_input("front", front)
        rt.set_input("stuck", stuck)
        rt.set_input("side", side)
        rt.step()
        assert repr(rt.value("base")) == base, f"cycle {cycle}"
        assert rt.value("drive")["activation-level"] is True
        who = [
            n
            for n in ("avoid", "escape", "follow-wall", "wander")
            if _active(rt.value(n)["activation-level"])
        ][0]
        assert who == IN_CONTROL[cycle], f"cycle {cycle}"
    assert seen == [b for _, b in SCHEDULE]
    assert "__f" not in rt.generated_source("drive")


def _active(a) -> bool:
    return a is True or (type(a) is not bool and a > 0)


def test_stack_through_grl_run_trace(grl_cli, tmp_path):
    # the inputs are a schedule indexed by cycle, so the program runs on its own
    fronts = " ".join(str(f) for (f, _, _), _ in SCHEDULE)
    stucks = " ".join("#t" if s else "#f" for (_, s, _), _ in SCHEDULE)
    sides = " ".join(str(s) for (_, _, s), _ in SCHEDULE)
    program = tmp_path / "stack.grl"
    program.write_text(
        f"\n(define-signal front (vector-ref #({fronts}) cycle))"
        f"\n(define-signal stuck (vector-ref #({stucks}) cycle))"
        f"\n(define-signal side (vector-ref #({sides}) cycle))"
        + BEHAVIORS
        + stack_source("behavior-or")
        + "(define-output base (motor-vector drive))\n"
    )
    ran = grl_cli("run", str(program), "--cycles", str(len(SCHEDULE)), "--trace", "base,front")
    assert ran.returncode == 0, ran.stderr
    out = ran.stdout.splitlines()
    assert out[0] == "cycle,time,base,front"
    rows = [line.split(",") for line in out[1:]]
    assert [r[0] for r in rows] == [str(i) for i in range(len(SCHEDULE))]
    assert [r[2] for r in rows] == [b for _, b in SCHEDULE]
    assert [r[3] for r in rows] == [str(f) for (f, _, _), _ in SCHEDULE]


def test_redefining_a_layer_while_running():
    rt = Runtime()
    rt.eval(
        "(define-input front 3000) (define-input stuck #f) (define-input side 3000)"
        + BEHAVIORS
        + stack_source("behavior-or")
    )
    rt.set_input("stuck", True)
    rt.step()
    assert repr(rt.value("drive")["motor-vector"]) == "(rt-vector -0.5 -100)"
    rt.eval("(define-signal escape (inhibit (behavior stuck (rt-vector -0.5 -100)) #t))")
    rt.step()  # escape is inhibited from the next cycle on: wander takes over
    assert repr(rt.value("drive")["motor-vector"]) == "(rt-vector 0.0 300)"
