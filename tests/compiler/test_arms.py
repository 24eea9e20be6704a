"""What only one arm of a signal `if` reads is computed inside that arm (parts.py `Arm`):
in the cycles that take the arm, and only then. A computation whose value a cycle does
not use cannot fail that cycle; one it uses fails it as before, located, committing
nothing (SPEC §7). What SPEC needs every cycle is still computed every cycle: named
signals, state elements and what they read, lifted procedures."""

from __future__ import annotations

import random

import pytest
from redefining import made_incrementally, refuse

import grl.compiler.assemble as assemble
import grl.compiler.parts as parts
import grl.runtime.relinking as relinking
from grl import Runtime
from grl.errors import RunError

PROGRAM = """
(define-input sonar (vector 1.0 2.0 3.0 4.0))
(define-input i 0)
(define-input near #t)
(define-signal pick (if near (let ((r (vector-ref sonar i))) (* r r)) (vector-min (vector-region sonar 1 2))))
(define-signal far (if near 0.0 (+ (vector-ref sonar i) 1.0)))
"""


def test_a_computation_the_cycle_does_not_use_does_not_fail_it():
    rt = Runtime()
    rt.eval(PROGRAM, "arms.grl")
    rt.step()
    assert (rt.value("pick"), rt.value("far")) == (1.0, 0.0)
    rt.set_input("near", False)  # pick's first arm is not taken: its vector-ref is not done
    rt.set_input("i", 7)
    with pytest.raises(RunError) as e:  # far's second arm is: it fails the cycle
        rt.step()
    assert str(e.value).startswith("arms.grl:6:1: run-time error: cycle 1: computing")
    assert "(vector-ref ...) in far failed: vector-ref: index 7 is out of range" in str(e.value)
    assert rt.cycle == 1 and rt.value("far") == 0.0  # nothing of the cycle committed
    rt.set_input("i", 2)
    rt.step()
    assert (rt.value("pick"), rt.value("far")) == (2.0, 4.0)
    rt.set_input("near", True)
    rt.set_input("i", -9)  # now only pick's first arm reads it
    with pytest.raises(RunError, match=r"arms.grl:5:1: .*\(vector-ref \.\.\.\) in pick failed"):
        rt.step()
    rt.set_input("near", False)
    rt.set_input("i", 3)
    rt.step()
    assert rt.cycle == 3 and (rt.value("pick"), rt.value("far")) == (2.0, 5.0)


def test_the_step_function_has_an_if_statement_that_grl_show_shows():
    rt = Runtime()
    rt.eval(PROGRAM, "arms.grl")
    lines = rt.generated_source("far").split("\n")
    assert len(lines) == 5 and all(x.endswith("# far  arms.grl:6:1") for x in lines[:3])
    assert lines[0].startswith("    if ") and lines[2].startswith("    else:")
    assert lines[3].startswith("        s") and "__vref" in lines[3] and "in far" in lines[3]
    local = lines[4].split()[0]
    assert lines[1].startswith(f"        {local} = 0.0") and f"{local} = (" in lines[4]


def test_what_the_test_or_both_arms_read_is_computed_every_cycle():
    rt = Runtime()
    rt.eval(
        """
(define-input v (vector 1.0 2.0))
(define-input i 0)
(define-input c #t)
(define-signal both (let ((r (vector-ref v i))) (if c r (* r 2.0))))
(define-signal tested (let ((r (vector-ref v i))) (if (> r 1.0) 1.0 0.0)))
""",
        "t.grl",
    )
    rt.step()
    rt.set_input("i", 5)
    with pytest.raises(RunError, match="vector-ref: index 5"):
        rt.step()
    src = rt.generated_source()
    assert src.count("__vref") == 2 and "    if " not in src.split("__vref")[0]


def test_nested_arms_cond_and_case():
    rt = Runtime()
    rt.eval(
        """
(define-input v (vector 1.0 2.0 3.0))
(define-input i 0)
(define-input j 0)
(define-input x 0.0)
(define-input k 'a)
(define-signal c (cond ((< x 0.0) (* 2.0 (vector-ref v i)))
                       ((< x 1.0) (+ 1.0 (vector-ref v j)))
                       (else (- (vector-ref v i) (vector-ref v j)))))
(define-signal s (case k ((a) (vector-ref v i)) ((b) (vector-ref v j)) (else -1.0)))
""",
        "t.grl",
    )
    rows = []
    for x, i, j, k in [
        (-1.0, 2, 9, "a"),  # c: only i is read; s: only i
        (0.5, 9, 1, "b"),  # c: only j; s: only j
        (2.0, 1, 2, "z"),  # c: both; s: neither
        (2.0, 9, 9, "z"),  # c fails
    ]:
        rt.set_input("x", x)
        rt.set_input("i", i)
        rt.set_input("j", j)
        rt.set_input("k", _symbol(rt, k))
        try:
            rt.step()
            rows.append((rt.value("c"), rt.value("s")))
        except RunError as e:
            rows.append(str(e).split("\n")[0])
    assert rows[:3] == [(6.0, 3.0), (3.0, 2.0), (-1.0, -1.0)]
    assert "computing (vector-ref ...) in c failed" in rows[3]
    assert "    if " in rt.generated_source("c") and "            " in rt.generated_source("c")


def _symbol(rt: Runtime, name: str) -> object:
    return rt.eval(f"'{name}")


def test_state_elements_and_lifted_procedures_in_an_arm_run_every_cycle():
    calls = []
    rt = Runtime()
    rt.define("count-call", lambda x: calls.append(x) or x)
    rt.eval(
        """
(define-input x 0.0)
(define-input c #f)
(define-signal late (if c (+ (previous x 0.0) 100.0) 0.0))
(define-signal lifted (if c ((lift count-call) (* x 2.0)) 0.0))
""",
        "t.grl",
    )
    for k in range(4):
        rt.set_input("x", float(k))
        rt.set_input("c", k == 3)
        rt.step()
    assert rt.value("late") == 102.0  # the previous advanced in the cycles c was false
    assert calls == [0.0, 2.0, 4.0, 6.0] and rt.value("lifted") == 6.0


def test_a_vector_reduce_in_an_arm_calls_its_procedure_every_cycle():
    # its procedure is a Scheme (or Python) procedure called at run time, like a lifted one
    calls = []
    rt = Runtime()
    rt.define("add", lambda acc, x: calls.append(x) or acc + x)
    rt.eval(
        """
(define-input v (vector 1.0 1.0))
(define-input c #f)
(define-signal s (if c (* 2.0 (vector-reduce add 0.0 v)) 0.0))
(define-signal t (if c (vector-reduce (lambda (a x) (if (> x 1.5) (car '()) (+ a x))) 0.0 v) 1.0))
""",
        "t.grl",
    )
    rt.step(2)
    assert calls == [1.0, 1.0, 1.0, 1.0] and (rt.value("s"), rt.value("t")) == (0.0, 1.0)
    rt.set_input("v", [1.0, 2.0])  # t's procedure fails, in an arm c does not take
    with pytest.raises(RunError, match=r"t.grl:5:1: .*vector-reduce"):
        rt.step()
    assert rt.cycle == 2
    reduces = [x for x in rt.generated_source().split("\n") if "__vreduce" in x]
    assert len(reduces) == 2 and all(x.startswith("    s") for x in reduces)  # at the top


def test_a_vector_choice_by_a_scalar_test():
    rt = Runtime()
    rt.eval(
        """
(define-input v (vector 1.0 2.0 3.0))
(define-input c #t)
(define-signal w (if c (vector-region v 1 2) 0.0))
""",
        "t.grl",
    )
    rt.step()
    assert list(rt.value("w")) == [2.0, 3.0]
    rt.set_input("c", False)
    rt.step()
    assert list(rt.value("w")) == [0.0, 0.0]


# --- random programs: the same values with and without arms ----------------------------


def random_program(seed: int, n: int = 60) -> str:
    """Scalar and vector signals under nested signal ifs, with shared sub-expressions
    (`let`), vector reads by a signal index and regions; every index in range."""
    rnd = random.Random(seed)
    out = [
        "(define-input v (vector 1.0 5.0 -2.0 7.5 3.0 0.25))",
        "(define-input x 0.5)",
        "(define-input y 2.0)",
        "(define-input k 1)",
    ]
    names = ["x", "y"]

    def leaf() -> str:
        return rnd.choice(
            [
                rnd.choice(names[-12:]),
                f"{rnd.uniform(-3, 3):.2f}",
                "(vector-ref v k)",
                f"(vector-min (vector-region v {rnd.randrange(3)} 3))",
                f"(vector-ref v {rnd.randrange(6)})",
            ]
        )

    def expr(depth: int) -> str:
        if depth == 0:
            return leaf()
        a, b = expr(depth - 1), expr(depth - 1)
        return rnd.choice(
            [
                f"(+ {a} {b})",
                f"(* {a} 0.5)",
                f"(min {a} {b})",
                f"(if (< {a} {b}) {expr(depth - 1)} {expr(depth - 1)})",
                f"(let ((r {a})) (if (> r 0.0) (* r r) (- r {b})))",
                f"(abs {a})",
            ]
        )

    for s in range(n):
        out.append(f"(define-signal z{s} {expr(rnd.randrange(1, 4))})")
        names.append(f"z{s}")
    out.append(f"(define-signal m (previous z{n - 1} 0.0))")
    return "\n".join(out) + "\n"


def rows(text: str, cycles: int = 8) -> list:
    rt = Runtime()
    rt.eval(text)
    out = []
    for c in range(cycles):
        rt.set_input("x", [0.5, -1.0, 3.0, 0.0][c % 4])
        rt.set_input("y", [2.0, -2.5, 0.1][c % 3])
        rt.set_input("k", c % 6)
        rt.step()
        out.append(values(rt))
    return out, rt


def values(rt: Runtime) -> dict:
    """Every named scalar signal's value, by type and repr (-0.0 is not 0.0)."""
    return {n: (type(x), repr(x)) for n in rt.names() if n != "v" for x in [rt.value(n)]}


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("chunk", [3, 200])
def test_random_programs_give_the_same_values_with_and_without_arms(monkeypatch, seed, chunk):
    monkeypatch.setattr(assemble, "CHUNK", chunk)
    text = random_program(seed)
    got, rt = rows(text)
    with monkeypatch.context() as m:
        m.setattr(parts, "_element_part", lambda part: True)  # no arm: every node at the top
        want, plain = rows(text)
    assert got == want
    assert "    if " not in plain.generated_source()
    if seed < 4:
        assert "    if " in rt.generated_source(), "no arm in the random program"


def mixed_program(seed: int, n: int = 10) -> str:
    """Signal ifs of every form (cond, case, and, or, when, unless, nested in tests and
    arms), `let`-shared nodes also read by state elements, lifted procedures, vector
    arms, group choices and a plan whose states read choices; every index in range."""
    rnd = random.Random(seed)
    out = [
        "(define-input v (vector 1.0 5.0 -2.0 7.5))",
        "(define-input x 0.5)",
        "(define-input k 1)",
        "(define-input c #t)",
        "(define-input s 'a)",
        "(define-register r 0.0)",
    ]
    names, shared = ["x", "r"], []

    def num(d: int) -> str:
        if d == 0:
            pool = [rnd.choice(names[-6:]), f"{rnd.uniform(-3, 3):.2f}", "(vector-ref v k)"]
            return rnd.choice(pool + shared[-2:] + ["(vector-min (vector-region v k 2))"])
        a, b = num(d - 1), num(d - 1)
        return rnd.choice(
            [
                f"(+ {a} {b})",
                f"(* {a} 0.5)",
                f"(min {a} {b})",
                f"(if {test(d - 1)} {a} {b})",
                f"(cond ({test(d - 1)} {a}) ({test(d - 1)} {b}) (else {num(d - 1)}))",
                f"(case s ((a) {a}) ((b) {b}) (else {num(d - 1)}))",
                f"(let ((q {a})) (if {test(d - 1)} (* q q) (- q {b})))",
                f"(if c (previous {a} 0.0) {b})",
                f"(if {test(d - 1)} (latch {a} c 0.0) (true-time (> {b} 0.0)))",
                f"(if c ((lift count) {a}) {b})",
                f"(vector-ref (if c (vector-region v 1 2) (vector {a} {b})) 1)",
                f"(rt-vector-rotation (if c (rt-vector {a} 1.0) (rt-vector 0.0 {b})))",
            ]
        )

    def test(d: int) -> str:
        a, b = num(d), num(d)
        return rnd.choice(
            [
                "c",
                f"(< {a} {b})",
                f"(and c (> {a} 0.0))",
                f"(or (< {a} 1.0) (not c))",
                f"(or (when c (> {a} {b})) (unless c (< {a} 0.0)))",
                f"(if c (> {a} 0.0) (< {b} 2.0))",
            ]
        )

    for i in range(n):
        if rnd.random() < 0.3:
            out.append(f"(define sh{i} {num(1)})")
            shared.append(f"sh{i}")
            out.append(f"(define-signal e{i} (rising-edge (> sh{i} 1.0)))")
        out.append(f"(define-signal z{i} {num(rnd.randrange(1, 4))})")
        names.append(f"z{i}")
    out.append(f"(define-plan (p) (while #t (wait {test(1)}) (set! r {num(2)}) (sleep 10)))")
    out.append("(start (p))")
    return "\n".join(out) + "\n"


def mixed_rows(text: str, cycles: int = 10) -> tuple[list, list]:
    calls: list = []
    rt = Runtime()
    rt.define("count", lambda a: calls.append(a) or a)
    rt.eval(text, "m.grl")
    out = []
    for c in range(cycles):
        rt.set_input("x", [0.5, -1.0, 3.0, 0.0, 2.5][c % 5])
        rt.set_input("k", c % 3)
        rt.set_input("c", c % 3 != 1)
        rt.set_input("s", _symbol(rt, "ab"[c % 2]))
        rt.step()
        out.append(values(rt))
    return out, calls


@pytest.mark.slow  # a long computation: in CI, not in the fast tier
@pytest.mark.parametrize("seed", range(10))
def test_mixed_programs_give_the_same_values_and_calls_with_and_without_arms(monkeypatch, seed):
    monkeypatch.setattr(assemble, "CHUNK", 3)
    text = mixed_program(seed)
    got = mixed_rows(text)
    with monkeypatch.context() as m:
        m.setattr(parts, "_element_part", lambda part: True)  # no arm: every node at the top
        want = mixed_rows(text)
    assert got == want  # every named signal, cycle by cycle, and every lifted call


# --- redefinition ----------------------------------------------------------------------


@pytest.mark.slow  # a long computation: in CI, not in the fast tier
def test_redefinitions_with_arms_against_the_full_relink(monkeypatch):
    monkeypatch.setattr(assemble, "CHUNK", 3)
    text = random_program(3, 30)
    steps = [
        "(define-signal z10 (if (< x 0.0) (* 2.0 (vector-ref v k)) (let ((r (+ y 1.0))) (* r r))))",
        "(define-signal z11 (+ z10 1.0))",
        "(define-signal z10 (+ x 1.0))",
        "(define-signal extra (if (> x 0.0) (vector-ref v k) (- (vector-ref v 0) 1.0)))",
        "(define shared (vector-ref v k))\n"
        "(define-signal s1 (if (> x 0.0) shared 0.0))\n(define-signal s2 (+ shared 1.0))",
        "(define inner (* 3.0 (vector-ref v k)))\n(define-signal s3 (if (> x 0.0) inner 0.0))",
        "(define-signal s4 (+ inner 1.0))",  # reads what was computed in s3's arm only
        "(define-signal s3 (if (> x 1.0) 2.0 (- y 1.0)))",
    ]
    taken = made_incrementally(monkeypatch)

    def run() -> list:
        rt = Runtime()
        rt.eval(text)
        out = []
        for s in steps:
            rt.eval(s)
            for c in range(3):
                rt.set_input("x", [0.5, -1.0, 3.0][c])
                rt.set_input("k", (c * 5) % 6)
                rt.step()
                out.append(values(rt))
        return out

    got = run()
    assert taken[1:] == [  # each redefinition's step function: incremental, or why not
        True,
        True,
        True,
        True,
        "the new s2 reads (vector-ref ...) in s1, not a local of every cycle",
        True,
        "the new s4 reads (* ...) in s3, not a local of every cycle",
        "another definition reads s3's nodes through a Scheme value",
    ]
    with monkeypatch.context() as m:
        m.setattr(relinking, "relink", refuse)
        want = run()
    assert got == want


def test_a_group_choice_computes_each_field_in_its_arm():
    rt = Runtime()
    rt.eval(
        """
(define-input sonar (vector 100.0 200.0 300.0))
(define-input i 0)
(define-input near #t)
(define-signal turn (if near (rt-vector (* 0.001 (vector-ref sonar i)) 0.0) (rt-vector 0.0 300.0)))
(define-output base turn)
""",
        "g.grl",
    )
    rt.step()
    assert rt.value("base").values == (0.1, 0.0)
    rt.set_input("near", False)
    rt.set_input("i", 3)  # out of range, and not read: near is false
    rt.step()
    assert rt.value("base").values == (0.0, 300.0)
    rt.set_input("near", True)
    with pytest.raises(
        RunError, match=r"g.grl:5:1: .*\(vector-ref \.\.\.\) in turn failed: vector-ref: index 3"
    ):
        rt.step()


def test_a_choice_a_plan_state_reads_is_computed_in_that_state():
    rt = Runtime()
    rt.eval(
        """
(define-input v (vector 1.0 2.0))
(define-input i 0)
(define-input c #f)
(define-register r 0.0)
(define-plan (p) (wait (> cycle 2)) (set! r (if c (vector-ref v i) -1.0)))
(start (p))
""",
        "p.grl",
    )
    rt.set_input("i", 9)  # out of range, but nothing reads it until the plan's set!
    rt.set_input("c", True)
    rt.step(4)  # cycle 3: the wait ends
    with pytest.raises(RunError, match="vector-ref: index 9"):
        rt.step()  # cycle 4: the set! state
    rt.set_input("i", 1)
    rt.step(2)
    assert rt.value("r") == 2.0


def test_a_vector_reduce_a_plan_state_reads_calls_its_procedure_every_cycle():
    calls = []
    rt = Runtime()
    rt.define("add", lambda acc, x: calls.append(x) or acc + x)
    rt.eval(
        """
(define-input v (vector 1.0 1.0))
(define-register r 0.0)
(define-plan (p) (wait (> cycle 2)) (set! r (vector-reduce add 0.0 v)))
(start (p))
""",
        "p.grl",
    )
    rt.step(3)
    assert calls == [1.0, 1.0] * 3  # SPEC 3: called every cycle, whatever state p is in
    rt.step(3)
    assert rt.value("r") == 2.0


def arbitration(n: int) -> str:
    """A `behavior-or` of n behaviors, pair i active below 10 (i + 1): its motor chain is
    n nested choices, each in an arm of the one before."""
    lines = ["(define-input range 0.0)"]
    lines += [
        f"(define-signal pair{i} (behavior (< range {10.0 * (i + 1)}) {i}))" for i in range(n)
    ]
    lines.append("(define-signal fallback (behavior #t -1))")
    pairs = " ".join(f"pair{i}" for i in range(n))
    lines.append(f"(define-output command (motor-vector (behavior-or {pairs} fallback)))")
    return "\n".join(lines)


def test_a_chain_of_hundreds_of_choices_nests_arms_only_so_deep(monkeypatch):
    # Python allows 100 levels of indentation: deeper than MAX_ARM_DEPTH, a choice is
    # computed as an expression inside the deepest arm (this program failed to compile)
    taken = made_incrementally(monkeypatch)

    def run() -> tuple[list, str]:
        rt = Runtime()
        rt.eval(arbitration(300), "arbitrate.grl")
        out = []
        for redefine in (
            None,
            "(define-signal pair250 (behavior (< range 1.0) 250))",
            "(define-signal next (+ command 1))",
        ):
            if redefine:
                rt.eval(redefine)
            for r in (5.0, 1005.0, 2505.0, 2995.0, 3005.0, 0.5):
                rt.set_input("range", r)
                rt.step()
                out.append(rt.value("command"))
        return out, rt.generated_source()

    def depth(source: str) -> int:  # the step function's body is at depth 1
        return max((len(x) - len(x.lstrip(" "))) // 4 for x in source.splitlines())

    got, source = run()
    assert got == [0, 100, 250, 299, -1, 0] + [0, 100, 251, 299, -1, 0] * 2
    assert taken[-1] is True  # the last definition took the incremental path
    assert depth(source) == parts.MAX_ARM_DEPTH + 1
    with monkeypatch.context() as m:
        m.setattr(relinking, "relink", refuse)
        want, full = run()
    assert got == want and depth(full) == parts.MAX_ARM_DEPTH + 1
