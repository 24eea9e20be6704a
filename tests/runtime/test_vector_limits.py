"""Issue 23: a vector far beyond any sensor's size is refused where it is defined, with
the limit in a located error, instead of seconds of conversion (a vector signal holds at
most 1,000,000 elements; Scheme's make- procedures build at most 2**24)."""

from __future__ import annotations

import numpy as np
import pytest

from grl import Runtime
from grl.cli import main
from grl.errors import GrlError, InputError, LinkError, RunError, SchemeError

PROGRAM = "(define-input front 3000.0)\n(define-signal near (< front 500))\n"


def loaded(tmp_path, text: str) -> tuple[Runtime, str]:
    """A runtime running PROGRAM, and the path of a file holding `text`."""
    rt = Runtime()
    rt.eval(PROGRAM)
    rt.step()
    path = tmp_path / "big.grl"
    path.write_text(text)
    return rt, str(path)


def test_a_100_million_element_input_is_refused_at_once_by_make_vector(tmp_path):
    rt, path = loaded(tmp_path, "\n(define-input sonar (make-vector 100000000 3000.0))\n")
    with pytest.raises(SchemeError) as e:
        rt.load(path)
    assert "make-vector: length 100000000 out of range (at most 16777216)" in e.value.sentence()
    assert (e.value.span.source, e.value.span.line, e.value.span.col) == (path, 2, 21)
    assert "sonar" not in rt.names()  # the transaction is undone, the program runs on
    rt.step()
    assert rt.value("near") is False


@pytest.mark.parametrize(
    ("form", "col"),
    [
        ("(define-input sonar (make-vector 2000000 3000.0))", 1),
        ("(define-signal table (make-vector 1000001 0))", 1),
        ("(define-register r (make-vector 1000001 #f))", 1),
        ("(define-signal s (+ front (make-vector 1000001 1.0)))", 18),
    ],
)
def test_a_vector_signal_longer_than_the_limit_is_a_located_link_error(tmp_path, form, col):
    rt, path = loaded(tmp_path, f"\n{form}\n")
    with pytest.raises(LinkError) as e:
        rt.load(path)
    assert "is too long for a signal: a vector signal holds at most 1,000,000 elements" in (
        e.value.sentence()
    )
    assert (e.value.span.line, e.value.span.col) == (2, col)
    rt.step()
    assert rt.value("near") is False


def test_the_cli_says_where_and_what_the_limit_is(tmp_path, capsys):
    path = tmp_path / "sonar.grl"
    path.write_text("; a typo of 16\n(define-input sonar (make-vector 16000000 3000.0))\n")
    assert main(["run", str(path), "--cycles", "1"]) == 1
    err = capsys.readouterr().err
    assert f"{path}:2:1: link error: a vector of 16,000,000 elements is too long" in err
    assert "Traceback" not in err


def test_a_vector_at_the_limit_is_a_signal_with_its_values():
    rt = Runtime()
    rt.eval(
        "(define-input scan (make-vector 1000000 3000.0))\n"
        "(define-input ids (make-vector 1000000 7))\n"
        "(define-signal total (vector-reduce + 0 ids))"
    )
    default = rt.definition("scan").default
    assert default.dtype == np.float64 and default.shape == (1_000_000,)
    assert (default == 3000.0).all()
    rt.step()
    assert rt.value("total") == 7_000_000


@pytest.mark.parametrize(
    ("text", "dtype", "values"),
    [
        ("(vector 1 2 3)", np.int64, [1, 2, 3]),
        ("(vector 1 2.5)", np.float64, [1.0, 2.5]),
        ("(vector #t #f)", np.bool_, [True, False]),
        ("(vector 1/2 3)", np.float64, [0.5, 3.0]),
        ("(vector 99999999999999999999 1.0)", np.float64, [1e20, 1.0]),
        ("(make-vector 0 0.0)", np.int64, []),
        ("(vector 9223372036854775807 -9223372036854775808)", np.int64, [2**63 - 1, -(2**63)]),
    ],
)
def test_a_default_vector_keeps_its_element_types(text, dtype, values):
    rt = Runtime()
    rt.eval(f"(define-input v {text})")
    default = rt.definition("v").default
    assert default.dtype == dtype and default.tolist() == values


def test_an_exact_integer_beyond_64_bits_is_still_refused():
    rt = Runtime()
    with pytest.raises(LinkError, match="too large for a vector element"):
        rt.eval("(define-input v (vector 99999999999999999999 1))")


def test_a_host_array_beyond_the_limit_is_refused_at_the_definition():
    rt = Runtime()
    rt.define("huge", np.zeros(1_000_001))
    with pytest.raises(LinkError, match="1,000,001 elements is too long"):
        rt.eval("(define-input v huge)")


def test_a_lifted_procedure_returning_a_huge_vector_fails_its_cycle():
    rt = Runtime()
    rt.eval(
        "(define-input x 1.0)\n(define-signal big ((lift (lambda (x) (make-vector 1000001 x))) x))"
    )
    with pytest.raises(RunError) as e:
        rt.step()
    assert "returned a vector of 1,000,001 elements; a vector signal holds at most 1,000,000" in (
        e.value.sentence()
    )
    assert rt.cycle == 0


def test_a_host_list_longer_than_any_input_is_refused_without_reading_it():
    rt = Runtime()
    rt.eval("(define-input sonar (make-vector 16 3000.0))")
    with pytest.raises(InputError, match="sonar wants a vector of 16, got a list of 1,000,001"):
        rt.set_input("sonar", [1.0] * 1_000_001)


def test_scheme_vectors_below_the_make_limit_still_work():
    rt = Runtime()
    assert rt.eval("(vector-length (make-vector 5000000 0))") == 5_000_000
    with pytest.raises(GrlError, match="at most 16777216"):
        rt.eval("(make-list 20000000 0)")
