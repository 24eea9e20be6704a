"""SPEC §4: the signal table, transactions and redefinition while running."""

from __future__ import annotations

import pytest

from grl import Runtime
from grl.errors import CycleError, GrlError, LinkError


def snapshot(rt: Runtime) -> dict:
    return {n: (c.definition, c.role, c.defined_at) for n, c in rt.table.cells.items()}


def test_a_follows_b_from_the_next_cycle():
    rt = Runtime()
    rt.eval("(define-signal b 1)\n(define-signal a (+ b 1))")
    t = rt.trace(["a"])
    rt.step(2)
    rt.eval("(define-signal b 10)")
    rt.step(2)
    assert t.column("a") == [2, 2, 11, 11]


def test_a_redefinition_is_seen_at_the_next_cycle_boundary_only():
    rt = Runtime()
    rt.eval("(define-signal b 1)")
    rt.step()
    rt.eval("(define-signal b 2)")
    assert rt.value("b") == 1  # the last cycle ran the old definition
    rt.step()
    assert rt.value("b") == 2


def test_a_signal_defined_after_the_last_cycle_has_no_value_yet():
    rt = Runtime()
    rt.eval("(define-signal b 1)")
    rt.step()
    rt.eval("(define-signal c 5)")
    with pytest.raises(GrlError, match="no cycle has run since c was defined"):
        rt.value("c")
    assert rt.value("b") == 1


def test_an_integrator_keeps_its_value_across_an_unrelated_redefinition():
    rt = Runtime()
    rt.eval("(define-signal i (integrator 1 0.0))\n(define-signal other 1)")
    t = rt.trace(["i"])
    rt.step(3)
    rt.eval("(define-signal other 2)\n(define-signal more (+ other cycle))")
    rt.step(3)
    assert t.column("i") == [0.0, 0.01, 0.02, 0.03, 0.04, 0.05]


def test_an_integrator_keeps_its_value_across_a_redefinition_of_its_own_definition():
    # same definition name, same ordinal, same kind: the same key
    rt = Runtime()
    rt.eval("(define-signal i (integrator 1 0.0))")
    t = rt.trace(["i"])
    rt.step(3)
    rt.eval("(define-signal i (integrator 2 0.0))")
    rt.step(3)
    assert t.column("i") == [0.0, 0.01, 0.02, 0.03, 0.05, 0.07]


def test_state_is_keyed_by_ordinal_within_the_definition():
    rt = Runtime()
    rt.eval("(define-signal x (+ (integrator 1 0.0) (previous cycle 0)))")
    rt.step(3)
    assert rt.value("x") == pytest.approx(0.02 + 1)
    # the same two elements in the same order keep their state
    rt.eval("(define-signal x (- (integrator 1 0.0) (previous cycle 0)))")
    rt.step()
    assert rt.value("x") == pytest.approx(0.03 - 2)


def test_a_new_key_or_another_kind_starts_from_its_initial_value():
    rt = Runtime()
    rt.eval("(define-signal i (integrator 1 0.0))")
    rt.step(3)
    rt.eval("(define-signal j (integrator 1 0.0))")  # a new name: a new key
    rt.eval("(define-signal i (previous 5 -1))")  # same key, another kind
    rt.step()
    assert (rt.value("j"), rt.value("i")) == (0.0, -1)


def test_state_that_left_the_program_starts_again_from_its_initial_value():
    rt = Runtime()
    rt.eval("(define-signal i (integrator 1 0.0))")
    rt.step(5)
    rt.eval("(define-signal i 0)")
    rt.step()
    rt.eval("(define-signal i (integrator 1 0.0))")
    rt.step()
    assert rt.value("i") == 0.0


def test_state_whose_shape_changed_starts_from_its_initial_value():
    rt = Runtime()
    rt.eval("(define-signal p (previous cycle 0))")
    rt.step(3)
    rt.eval("(define-signal p (previous (vector cycle cycle) (vector 7 7)))")
    rt.step()
    assert rt.value("p").tolist() == [7, 7]


def _refuse(linker, table):
    from grl.compiler.change import Fallback

    raise Fallback("full relinks only")


@pytest.mark.parametrize("full", [False, True])
def test_a_state_element_holding_another_type_than_its_initial_value_keeps_it(monkeypatch, full):
    import grl.runtime.relinking as relinking

    if full:  # the same through the full relink as through the incremental one
        monkeypatch.setattr(relinking, "relink", _refuse)
    rt = Runtime()
    rt.eval(
        "(define-input c #f)\n(define-signal z (when c 2.0))\n(define-signal pv (previous z 0.0))"
    )
    rt.step(2)
    assert rt.value("pv") is False
    rt.eval("(define-signal w (not c))")  # same key, same kind: the value is kept (SPEC 4)
    rt.step()
    assert rt.value("pv") is False
    rt.eval("(define-input x 0.5)\n(define-signal z (* 2.0 x))")  # now certainly a float
    rt.step()
    assert rt.value("pv") == 0.0  # #f is no value of a float previous: its initial value


BAD = [
    ("(define-signal b (+ a 1))", CycleError, "combinational loop: b -> a -> b"),
    ("(define-signal b (* 2 ghost))", GrlError, "unbound variable: ghost"),
    (
        "(define-signal ghost)\n(define-signal b ghost)",
        LinkError,
        "ghost is declared but never defined",
    ),
    ("(define-input flag #t)\n(define-signal b (+ flag 1))", LinkError, "type clash"),
    (
        "(define-signal b 5)\n(define-signal c (vector-min b))",
        LinkError,
        "expected a vector signal",
    ),
]


@pytest.mark.parametrize(("bad", "error", "message"), BAD)
def test_a_refused_redefinition_leaves_the_table_and_the_running_program_as_they_were(
    bad, error, message
):
    rt = Runtime()
    rt.eval("(define-signal b 1)\n(define-signal a (+ b 1))\n(define-signal i (integrator a 0.0))")
    t = rt.trace(["a", "i"])
    rt.step(2)
    before = snapshot(rt)
    source_before = rt.generated_source()
    with pytest.raises(error, match=message.replace("(", r"\(")) as e:
        rt.eval("\n" + bad)
    assert e.value.span is not None and e.value.span.line >= 2
    assert snapshot(rt) == before
    assert rt.generated_source() == source_before
    rt.step(2)
    assert t.column("a") == [2, 2, 2, 2]
    assert t.column("i") == [0.0, 0.02, 0.04, 0.06]


def test_a_refused_transaction_undoes_every_definition_it_made():
    rt = Runtime()
    rt.eval("(define-signal b 1)")
    with pytest.raises(CycleError):
        rt.eval(
            "(define-signal b 2)\n(define-signal fresh 3)\n(define-signal x)\n(define-signal x (+ x 1))"
        )
    assert list(rt.table.cells) == ["b"]
    rt.step()
    assert rt.value("b") == 1
    # the names it made can be defined again later, and what refers to them works
    rt.eval("(define-signal fresh 4)\n(define-signal x (+ fresh 1))")
    rt.step()
    assert rt.value("x") == 5


def test_plain_scheme_side_effects_of_a_refused_transaction_stay():
    rt = Runtime()
    with pytest.raises(CycleError):
        rt.eval("(define helper 42)\n(define-signal x)\n(define-signal x (+ x 1))")
    assert rt.eval("helper") == 42


def test_load_is_one_transaction(tmp_path):
    good = tmp_path / "good.grl"
    good.write_text("(define-signal late)\n(define-signal x (+ late 1))\n(define-signal late 1)\n")
    bad = tmp_path / "bad.grl"
    bad.write_text("\n(define-signal x 100)\n(define-signal y)\n")
    rt = Runtime()
    rt.load(str(good))
    rt.step()
    with pytest.raises(LinkError) as e:
        rt.load(str(bad))
    assert str(e.value.span) == f"{bad}:3:1"
    rt.step()
    assert rt.value("x") == 2


def test_state_built_outside_definitions_in_two_transactions_is_two_elements():
    rt = Runtime()
    rt.eval("(define p1 (previous cycle 100))\n(define-signal a p1)")
    rt.step(3)
    rt.eval("(define p2 (previous cycle 200))\n(define-signal b p2)")
    rt.step()
    assert (rt.value("a"), rt.value("b")) == (2, 200)


def test_a_state_element_built_by_a_signal_procedure_is_keyed_by_the_caller():
    rt = Runtime()
    rt.eval(
        "(define (smooth x) (previous x 0))\n(define-signal a (smooth cycle))\n"
        "(define-signal b (+ (smooth (* 2 cycle)) (smooth (* 3 cycle))))"
    )
    rt.step(3)
    assert (rt.value("a"), rt.value("b")) == (1, 5)
    rt.eval("(define-signal b (- (smooth (* 2 cycle)) (smooth (* 3 cycle))))")
    rt.step()
    assert rt.value("b") == 4 - 6


def test_a_scheme_error_after_some_definitions_rolls_them_back():
    rt = Runtime()
    rt.eval("(define-signal a 1)")
    with pytest.raises(GrlError, match="car") as e:
        rt.eval("(define-signal a 2)\n(define-signal fresh 3)\n(car '())")
    assert e.value.span.line == 3
    assert list(rt.table.cells) == ["a"]
    rt.step()
    assert rt.value("a") == 1


def test_an_input_redefined_as_a_signal_is_no_longer_an_input():
    from grl.errors import InputError

    rt = Runtime()
    rt.eval("(define-input speed 0.0)")
    rt.set_input("speed", 2.0)
    rt.allow_change("speed")  # the host feeds speed: it accepts that it stops being an input
    rt.eval("(define-signal speed 7.0)")
    with pytest.raises(InputError, match="not an input"):
        rt.set_input("speed", 1.0)
    rt.step()
    assert rt.value("speed") == 7.0
