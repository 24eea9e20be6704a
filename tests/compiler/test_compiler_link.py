"""SPEC §6, §9: linking: feedback through state, combinational loops refused with the
loop's names, undefined and declared-only signals, type clashes, constant folding, and
the generated step function's source."""

from __future__ import annotations

import re

import pytest

from grl import Runtime
from grl.errors import CycleError, LinkError


def column(src: str, name: str, cycles: int) -> list:
    rt = Runtime()
    rt.eval(src)
    t = rt.trace([name])
    rt.step(cycles)
    return t.column(name)


def test_a_counter_through_previous_counts():
    assert column("(define-signal n)\n(define-signal n (previous (+ n 1) 0))", "n", 5) == [
        0,
        1,
        2,
        3,
        4,
    ]


def test_a_feedback_loop_through_an_integrator_works():
    # x' = 1 - x, Euler with dt 0.01: x(k+1) = x(k) + (1 - x(k)) * 0.01
    got = column("(define-signal x)\n(define-signal x (integrator (- 1 x) 0.0))", "x", 4)
    assert got == pytest.approx([0.0, 0.01, 0.0199, 0.029701])


def test_a_loop_through_two_signals_and_a_previous_works():
    src = """(define-signal b)
(define-signal a (previous b 0))
(define-signal b (+ a 2))"""
    assert column(src, "a", 4) == [0, 2, 4, 6]


@pytest.mark.parametrize(
    ("src", "names"),
    [
        ("(define-signal n)\n(define-signal n (+ n 1))", ["n"]),
        ("(define-signal a)\n(define-signal b (+ a 1))\n(define-signal a (* b 2))", ["a", "b"]),
        (
            "(define-signal a)\n(define-signal c (- a))\n(define-signal b (+ c 1))\n(define-signal a (* b 2))",
            ["a", "b", "c"],
        ),
        # latch, edges, toggle and true-time use this cycle's input: still a loop
        ("(define-signal n)\n(define-signal n (latch (+ n 1) #t 0))", ["n"]),
        ("(define-signal b)\n(define-signal b (not (rising-edge b)))", ["b"]),
        ("(define-signal b)\n(define-signal b (toggle (not b) #f))", ["b"]),
        ("(define-signal b)\n(define-signal b (< (true-time b) 1))", ["b"]),
    ],
)
def test_a_combinational_loop_is_a_cycle_error_naming_the_loop(src, names):
    rt = Runtime()
    with pytest.raises(CycleError) as e:
        rt.eval("\n" + src)
    msg = e.value.sentence()
    assert "combinational loop" in msg
    loop = msg.split("combinational loop: ")[1].split(" (")[0].split(" -> ")
    assert sorted(set(loop)) == sorted(names)
    assert loop[0] == loop[-1]
    assert e.value.span is not None and e.value.span.line >= 2
    assert rt.table.cells == {}


def test_a_loop_inside_one_definition_through_a_latch_is_refused():
    with pytest.raises(CycleError, match="combinational loop"):
        Runtime().eval(
            "(define-signal a) (define-signal l (latch (+ a 1) #t 0)) (define-signal a (* l 2))"
        )


def test_an_unbound_name_is_refused_by_eval():
    rt = Runtime()
    with pytest.raises(Exception, match="unbound variable: nowhere") as e:
        rt.eval("\n(define-signal x (+ nowhere 1))")
    assert e.value.span.line == 2


def test_a_declared_only_signal_at_the_end_of_a_transaction_is_a_link_error():
    rt = Runtime()
    with pytest.raises(LinkError, match="ghost is declared but never defined") as e:
        rt.eval("\n(define-signal ghost)\n(define-signal x (+ ghost 1))")
    assert (e.value.span.line, e.value.span.col) == (2, 1)
    assert rt.table.cells == {}


def test_a_declaration_defined_in_a_later_form_of_the_same_transaction_links():
    rt = Runtime()
    rt.eval("(define-signal late)\n(define-signal x (+ late 1))\n(define-signal late 41)")
    rt.step()
    assert rt.value("x") == 42


@pytest.mark.parametrize(
    ("src", "words"),
    [
        ("(define-input flag #f)\n(define-signal x (+ flag 1))", ["+", "flag", "bool"]),
        ("(define-input mode 'fast)\n(define-signal x (< mode 3))", ["<", "mode", "symbol"]),
    ],
)
def test_a_type_clash_is_a_link_error(src, words):
    with pytest.raises(LinkError) as e:
        Runtime().eval("\n" + src)
    for w in words:
        assert w in e.value.sentence()
    assert e.value.span.line == 3


def test_a_procedure_is_not_a_signal():
    with pytest.raises(LinkError, match="a procedure is not a signal"):
        Runtime().eval("(define-signal f car)")


def test_a_string_is_not_a_run_time_value():
    with pytest.raises(LinkError, match="string"):
        Runtime().eval('(define-signal s "text")')


def test_constants_are_folded_at_link_time():
    rt = Runtime()
    rt.eval("(define-signal k 3)\n(define-signal x (+ k 4))\n(define-signal y (* x cycle))")
    rt.step(3)
    assert rt.value("x") == 7 and rt.value("y") == 14
    assert "(7 * __cycle)" in rt.generated_source("y")


def assignments(source: str) -> dict[str, list[str]]:
    """label → the assignment lines whose comment is `# label  file:line:col`."""
    out: dict[str, list[str]] = {}
    for line in source.splitlines():
        m = re.match(r"    \w+ = .*  # (\S+)  (\S+:\d+:\d+)$", line)
        if m:
            out.setdefault(m.group(1), []).append(m.group(2))
    return out


def test_generated_source_has_one_assignment_per_signal_with_its_location(tmp_path):
    src = tmp_path / "robot.grl"
    src.write_text("""
(define-input sonar (make-vector 16 3000.0))
(define-signal front (vector-min (vector-region-circular sonar 15 3)))
(define-signal blocked? (< front 500))
(define-signal speed (if blocked? 0.0 300.0))
(define-signal odo (integrator speed 0.0))
(define-signal k 3)
(define-signal alias odo)
(define-output base (rt-vector 0.8 speed))
""")
    rt = Runtime()
    rt.load(str(src))
    code = rt.generated_source()
    got = assignments(code)
    f = str(src)
    assert got["sonar"] == [f"{f}:2:1"]
    assert got["front"] == [f"{f}:3:1"]
    assert got["blocked?"] == [f"{f}:4:1"]
    assert got["speed"] == [f"{f}:5:1"]
    assert got["odo"] == [f"{f}:6:1"]
    assert got["k"] == [f"{f}:7:1"]
    assert got["alias"] == [f"{f}:8:1"]
    assert got["base.rotation"] == [f"{f}:9:1"] and got["base.translation"] == [f"{f}:9:1"]
    assert code.startswith("def __grl_step(")
    assert rt.generated_source("front").count("\n") == 1  # its own line and the region's
    assert "# odo" in rt.generated_source("odo")
    assert "# alias" not in rt.generated_source("odo")


def test_generated_source_is_registered_for_tracebacks():
    import linecache

    rt = Runtime()
    rt.eval("(define-signal x (+ cycle 1))")
    filename = rt.step_function.filename
    assert filename.startswith("<grl step ")
    assert "".join(linecache.getlines(filename)) == rt.generated_source()


def test_only_named_signals_and_what_they_read_are_computed():
    rt = Runtime()
    rt.eval("(define unused (* cycle 1000))\n(define-signal x (+ cycle 1))")
    assert "1000" not in rt.generated_source()


def test_a_constant_test_chooses_at_link_time_without_warnings(recwarn):
    rt = Runtime()
    rt.eval(
        "(define-signal k 5)\n(define-signal x (if k cycle 0))\n(define-signal e (rising-edge 5))"
    )
    rt.step(2)
    assert (rt.value("x"), rt.value("e")) == (1, False)
    assert "if" not in rt.generated_source("x")
    assert not [w for w in recwarn if issubclass(w.category, SyntaxWarning)]
