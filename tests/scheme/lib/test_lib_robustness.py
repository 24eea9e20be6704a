"""Properties of the standard procedures: arithmetic laws, and that bad arguments of
any type give a SchemeError, never a Python exception."""

from __future__ import annotations

import itertools
import math
from fractions import Fraction as Q

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scheme_cases import Ch, Dot, Sy, prim, scm

exact_ints = st.integers(min_value=-(10**30), max_value=10**30)
rationals = st.fractions(max_denominator=10**12).map(
    lambda q: q.numerator if q.denominator == 1 else q
)
exacts = st.one_of(exact_ints, rationals)
floats = st.floats(allow_nan=False, allow_infinity=False, width=64)
nonzero_ints = exact_ints.filter(lambda n: n != 0)


@settings(deadline=None)
@given(exacts, exacts)
def test_exact_addition_and_multiplication(a, b):
    add, mul, sub, div = prim("+"), prim("*"), prim("-"), prim("/")
    assert add(a, b) == add(b, a) == a + b
    assert mul(a, b) == a * b
    assert sub(add(a, b), b) == a
    if b != 0:
        assert mul(div(a, b), b) == a
    for r in (add(a, b), mul(a, b), sub(a, b)):
        assert type(r) is int or (type(r) is Q and r.denominator != 1)


@settings(deadline=None)
@given(exact_ints, nonzero_ints)
def test_integer_division_identities(n, d):
    from grl.scheme.values import as_tuple

    for name in ("floor/", "truncate/"):
        q, r = as_tuple(prim(name)(n, d))
        assert q * d + r == n and abs(r) < abs(d)
    assert prim("modulo")(n, d) == n % d
    # remainder has the sign of n (exact arithmetic: floats would round big n)
    assert prim("remainder")(n, d) == (abs(n) % abs(d)) * (1 if n >= 0 else -1)


@settings(deadline=None)
@given(rationals)
def test_rounding_of_rationals(q):
    assert prim("floor")(q) == math.floor(q)
    assert prim("ceiling")(q) == math.ceil(q)
    assert prim("round")(q) == round(q)
    assert prim("truncate")(q) == math.trunc(q)


@settings(deadline=None)
@given(exacts)
def test_sqrt_of_a_square_is_exact(q):
    sq = prim("square")(q)
    assert prim("sqrt")(sq) == abs(q)
    assert prim("exact?")(prim("sqrt")(sq))


@settings(deadline=None)
@given(floats)
def test_exact_of_a_float_is_exact_and_returns(x):
    e = prim("exact")(x)
    assert type(e) in (int, Q)
    assert prim("inexact")(e) == x


@settings(deadline=None)
@given(st.one_of(exacts, floats))
def test_number_string_round_trip(x):
    s = prim("number->string")(x)
    back = prim("string->number")(s)
    assert prim("eqv?")(back, x) or (x == 0 and back == 0)


def _rect(parts):
    from grl.reader.exact_complex import rectangular

    return rectangular(*parts)


exact_complexes = st.tuples(exacts, exacts).map(_rect)
inexact_complexes = st.builds(complex, st.floats(width=64), st.floats(width=64))


@settings(deadline=None)
@given(exact_complexes, exact_complexes)
def test_exact_complex_arithmetic(a, b):
    add, mul, sub, div = prim("+"), prim("*"), prim("-"), prim("/")
    assert add(a, b) == add(b, a)
    assert sub(add(a, b), b) == a
    if b != 0:
        assert mul(div(a, b), b) == a
    for r in (add(a, b), mul(a, b), sub(a, b)):
        assert prim("exact?")(r)
        assert prim("real?")(r) == (prim("imag-part")(r) == 0)  # normalized
    m = prim("magnitude")(a)
    if prim("exact?")(m):  # |a| is exact when it is rational: then |a*a| is |a|^2
        assert prim("magnitude")(mul(a, a)) == m * m


@settings(deadline=None)
@given(st.one_of(exact_complexes, inexact_complexes))
def test_complex_number_string_round_trip(z):
    back = prim("string->number")(prim("number->string")(z))
    assert prim("eqv?")(back, z)


@settings(deadline=None)
@given(exact_ints)
def test_number_string_in_every_radix(n):
    for radix in (2, 8, 16):
        assert prim("string->number")(prim("number->string")(n, radix), radix) == n


def _pool() -> list:
    from grl.reader.exact_complex import ExactComplex

    literals = [
        0,
        1,
        -1,
        2,
        3,
        10**20,
        Q(1, 2),
        Q(-7, 3),
        0.0,
        -0.0,
        1.5,
        -2.0,
        math.inf,
        math.nan,
        True,
        False,
        (),
        (1, 2),
        Dot((1,), 2),
        [1, 2],
        [Ch("a")],
        b"\x01",
        "abc",
        "",
        Ch("a"),
        Ch("λ"),
        Sy("x"),
        ExactComplex(1, 2),
        ExactComplex(Q(1, 2), -1),
        complex(0.0, 1.0),
        complex(-1.5, -0.0),
        complex(math.inf, math.nan),
    ]
    return literals


_SKIP = {
    # touch the file system, read the console, leave the process or call procedures
    "open-input-file",
    "open-output-file",
    "open-binary-input-file",
    "open-binary-output-file",
    "delete-file",
    "file-exists?",
    "call-with-input-file",
    "call-with-output-file",
    "with-input-from-file",
    "with-output-to-file",
    "exit",
    "emergency-exit",
    "call-with-port",
    "member",
    "assoc",
}


def _library_procedures():
    import grl.scheme.lib  # noqa: F401
    from grl.scheme.primitives import PRIMITIVES

    for name, fn in PRIMITIVES.items():
        module = getattr(fn, "__module__", "") or ""
        if module.startswith("grl.scheme.lib") and name not in _SKIP and hasattr(fn, "arity"):
            yield name, fn


@pytest.mark.slow  # a long computation: in CI, not in the fast tier
@pytest.mark.parametrize("arity", [1, 2, 3])
def test_any_arguments_give_scheme_errors_only(arity, capsys, monkeypatch):
    import io

    from grl.errors import SchemeError

    monkeypatch.setattr("sys.stdin", io.StringIO(""))
    pool = _pool()
    for name, fn in _library_procedures():
        lo, hi = fn.arity
        if arity < lo or (hi is not None and arity > hi):
            continue
        combos = (
            itertools.product(pool, repeat=arity)
            if arity < 3
            else itertools.islice(itertools.product(pool, repeat=3), 0, None, 13)
        )
        for args in combos:
            try:
                fn(*[scm(a) for a in args])
            except SchemeError:
                pass
            except Exception as e:  # the point: report what escaped
                pytest.fail(f"({name} {' '.join(map(repr, args))}) raised {e!r}")


@settings(max_examples=50, deadline=None)
@given(st.lists(st.integers(-5, 5), max_size=30), st.integers(0, 40))
def test_list_operations_agree_with_python(items, k):
    lst = scm(tuple(items))
    assert prim("length")(lst) == len(items)
    assert list(prim("reverse")(lst)) == items[::-1]
    if k < len(items):
        assert prim("list-ref")(lst, k) == items[k]
        assert list(prim("list-tail")(lst, k)) == items[k:]
    assert list(prim("append")(lst, lst)) == items + items
    assert list(prim("vector->list")(prim("list->vector")(lst))) == items
