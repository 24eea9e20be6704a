"""R7RS 6.1 equivalence, 6.3 booleans, 6.4 pairs and lists, 6.5 symbols."""

from __future__ import annotations

from fractions import Fraction as Q

import pytest
from scheme_cases import Ch, Dot, Sy, apply, check, check_error, prim, scm

EQUIVALENCE = [
    ("eqv?", (2, 2), True),
    ("eqv?", (2, 2.0), False),
    ("eqv?", (True, 1), False),
    ("eqv?", (False, 0), False),
    ("eqv?", (Q(1, 2), Q(1, 2)), True),
    ("eqv?", (0.0, -0.0), False),
    ("eqv?", (Ch("a"), Ch("a")), True),
    ("eqv?", (Sy("a"), Sy("a")), True),
    ("eqv?", ("", ""), False),
    ("eqv?", ((), ()), True),
    ("eqv?", ((1,), (1,)), False),
    ("eq?", ((), ()), True),
    ("eq?", (Sy("x"), Sy("x")), True),
    ("eq?", (10**20, 10**20), True),
    ("eq?", (Ch("a"), Ch("a")), True),
    ("eq?", ((1,), (1,)), False),
    ("eq?", (True, 1), False),
    ("eq?", ([], []), False),
    ("equal?", (2, 2.0), False),
    ("equal?", (True, 1), False),
    ("equal?", ((1, (2, [3, "x"])), (1, (2, [3, "x"]))), True),
    ("equal?", ("ab", "ab"), True),
    ("equal?", ("ab", "aB"), False),
    ("equal?", (b"\x01", b"\x01"), True),
    ("equal?", ([1, 2], [1, 2.0]), False),
    ("equal?", (Dot((1,), 2), Dot((1,), 2)), True),
]

BOOLEANS_AND_SYMBOLS = [
    ("not", (False,), True),
    ("not", (0,), False),
    ("not", ((),), False),
    ("not", (True,), False),
    ("boolean?", (False,), True),
    ("boolean?", (0,), False),
    ("boolean?", ((),), False),
    ("boolean=?", (True, True), True),
    ("boolean=?", (False, False, False), True),
    ("boolean=?", (True, False), False),
    ("symbol?", (Sy("a"),), True),
    ("symbol?", ("a",), False),
    ("symbol=?", (Sy("a"), Sy("a"), Sy("a")), True),
    ("symbol=?", (Sy("a"), Sy("b")), False),
    ("symbol->string", (Sy("flying-fish"),), "flying-fish"),
    ("string->symbol", ("mISSISSIppi",), Sy("mISSISSIppi")),
]

PAIRS_AND_LISTS = [
    ("pair?", ((1, 2),), True),
    ("pair?", ((),), False),
    ("pair?", ([1, 2],), False),
    ("cons", (1, 2), Dot((1,), 2)),
    ("cons", (1, ()), (1,)),
    ("car", ((1, 2),), 1),
    ("cdr", ((1, 2),), (2,)),
    ("cdr", (Dot((1,), 2),), 2),
    ("cadr", ((1, 2, 3),), 2),
    ("cddr", ((1, 2, 3),), (3,)),
    ("caar", (((1,), 2),), 1),
    ("cdar", (((1, 5), 2),), (5,)),
    ("caddr", ((1, 2, 3),), 3),
    ("cadddr", ((1, 2, 3, 4),), 4),
    ("cddddr", ((1, 2, 3, 4, 5),), (5,)),
    ("caadr", ((1, (2,)),), 2),
    ("null?", ((),), True),
    ("null?", ((1,),), False),
    ("null?", (False,), False),
    ("list?", ((1, 2),), True),
    ("list?", ((),), True),
    ("list?", (Dot((1,), 2),), False),
    ("list?", (5,), False),
    ("make-list", (2, 0), (0, 0)),
    ("make-list", (0,), ()),
    ("list", (), ()),
    ("list", (1, 2), (1, 2)),
    ("length", ((1, 2, 3),), 3),
    ("length", ((),), 0),
    ("append", (), ()),
    ("append", ((1,), (2, 3)), (1, 2, 3)),
    ("append", ((1,), (2,), (), (3, 4)), (1, 2, 3, 4)),
    ("append", ((1,), 2), Dot((1,), 2)),
    ("append", ((), 5), 5),
    ("append", ((1,),), (1,)),
    ("reverse", ((1, (2, 3), 4),), (4, (2, 3), 1)),
    ("reverse", ((),), ()),
    ("list-tail", ((1, 2, 3), 1), (2, 3)),
    ("list-tail", ((1, 2), 2), ()),
    ("list-ref", ((Sy("a"), Sy("b"), Sy("c")), 2), Sy("c")),
    ("list-copy", ((1, 2),), (1, 2)),
    ("list-copy", (5,), 5),
    ("list-copy", (Dot((1, 2), 3),), Dot((1, 2), 3)),
    ("memq", (Sy("c"), (Sy("a"), Sy("c"), Sy("d"))), (Sy("c"), Sy("d"))),
    ("memq", (Sy("z"), (Sy("a"),)), False),
    ("memv", (101, (100, 101, 102)), (101, 102)),
    ("memv", (1.0, (1, 2)), False),
    ("member", ((1,), (2, (1,), 3)), ((1,), 3)),
    ("member", ("b", ("a", "b")), ("b",)),
    ("memq", (1, ()), False),
    ("assq", (Sy("b"), ((Sy("a"), 1), (Sy("b"), 2))), (Sy("b"), 2)),
    ("assq", (Sy("d"), ((Sy("a"), 1),)), False),
    ("assv", (5, ((2, 3), (5, 7))), (5, 7)),
    ("assoc", ((5,), (((2,), 3), ((5,), 7))), ((5,), 7)),
    ("assoc", (2.0, ((1, 1), (2, 4))), False),
]


@pytest.mark.parametrize(
    ("name", "args", "expected"), EQUIVALENCE + BOOLEANS_AND_SYMBOLS + PAIRS_AND_LISTS
)
def test_results(name, args, expected):
    check(name, args, expected)


@pytest.mark.parametrize(
    ("name", "args", "fragment"),
    [
        ("car", (5,), "car: expected a pair, got 5"),
        ("cdr", ((),), "cdr: expected a pair, got ()"),
        ("cadr", ((1,),), "cadr: expected a pair, got ()"),
        ("set-car!", ((), 1), "expected a pair"),
        ("set-cdr!", (5, 1), "set-cdr!: expected a pair"),
        ("length", (Dot((1,), 2),), "a proper list"),
        ("length", (5,), "length: expected a proper list, got 5"),
        ("reverse", (Dot((1,), 2),), "reverse: expected a proper list"),
        ("append", (Dot((1,), 2), (3,)), "append: expected a proper list (argument 1)"),
        ("list-tail", ((1, 2), 3), "list-tail: index 3 out of range for a list of length 2"),
        ("list-ref", ((1, 2, 3), 3), "list-ref: index 3 out of range for a list of length 3"),
        ("list-ref", ((1, 2, 3), 5), "list-ref: index 5 out of range for a list of length 3"),
        ("list-ref", ((1,), -1), "an exact non-negative integer"),
        ("list-ref", ((1,), 0.0), "an exact non-negative integer (argument 2), got 0.0"),
        ("list-ref", ((1,), True), "got #t"),
        ("make-list", (-1,), "make-list: expected an exact"),
        ("memq", (1, Dot((2,), 3)), "memq: expected a proper list"),
        ("assq", (1, (1, 2)), "assq: expected a pair in the association list, got 1"),
        ("boolean=?", (True, 1), "boolean=?: expected a boolean (argument 2), got 1"),
        ("symbol=?", (Sy("a"), "a"), "expected a symbol"),
        ("symbol->string", ("a",), "symbol->string: expected a symbol"),
        ("string->symbol", (Sy("a"),), "string->symbol: expected a string"),
    ],
)
def test_errors(name, args, fragment):
    check_error(name, args, fragment)


def _circular():
    lst = scm((1, 2, 3))
    lst.cdr.cdr.cdr = lst
    return lst


def test_circular_lists():
    lst = _circular()
    assert prim("list?")(lst) is False
    assert prim("pair?")(lst) is True
    for name in ("length", "reverse", "list-copy"):
        with pytest.raises(Exception, match="circular list"):
            prim(name)(lst)
    with pytest.raises(Exception, match="circular"):
        prim("memq")(99, lst)
    assert prim("memv")(2, lst) is lst.cdr
    assert prim("list-ref")(lst, 7) == 2  # walking a circular list a bounded way is fine
    one = scm((1,))
    one.cdr = one
    assert prim("list?")(one) is False


@pytest.mark.slow  # a long computation: in CI, not in the fast tier
def test_long_lists_do_not_recurse():
    n = 10**6
    lst = prim("make-list")(n, 0)
    assert prim("length")(lst) == n
    assert prim("list?")(lst) is True
    assert prim("length")(prim("reverse")(lst)) == n
    assert prim("memv")(1, lst) is False
    assert prim("equal?")(lst, prim("list-copy")(lst)) is True


def test_append_shares_its_last_argument():
    tail = scm((2, 3))
    result = prim("append")(scm((1,)), tail)
    assert result.cdr is tail
    first = scm((1,))
    assert prim("append")(first, tail) is not first


def test_mutation():
    lst = scm((1, 2, 3))
    prim("set-car!")(lst, 10)
    prim("set-cdr!")(lst.cdr, scm((30,)))
    prim("list-set!")(lst, 2, 99)
    assert prim("equal?")(lst, scm((10, 2, 99)))
    copy = prim("list-copy")(lst)
    prim("set-car!")(copy, 0)
    assert lst.car == 10


def test_member_and_assoc_with_a_predicate():
    # (member 2.0 '(1 2 3) =) and (assoc 2.0 '((1 1) (2 4) (3 9)) =)
    num_eq = prim("=")
    assert prim("equal?")(prim("member")(2.0, scm((1, 2, 3)), num_eq), scm((2, 3)))
    assert prim("equal?")(prim("assoc")(2.0, scm(((1, 1), (2, 4), (3, 9))), num_eq), scm((2, 4)))
    seen = []
    prim("member")(0, scm((5, 6)), lambda a, b: seen.append((a, b)) or False)
    assert seen == [(0, 5), (0, 6)]  # the key is the first argument of the predicate


def test_symbols():
    a = apply("string->symbol", ("hello",))
    assert a is apply("string->symbol", ("hello",))
    s = apply("symbol->string", (Sy("abc"),))
    s.s = "xyz"  # a fresh string: mutating it leaves the symbol alone
    assert apply("symbol->string", (Sy("abc"),)).s == "abc"
    u = apply("string->uninterned-symbol", ("hello",))
    assert u is not a and prim("symbol?")(u) and prim("eq?")(u, a) is False


def test_equal_on_deep_nesting_answers():
    from grl.reader.datum import NIL, Pair

    a, b = NIL, NIL
    for _ in range(100_000):
        a, b = Pair(a, NIL), Pair(b, NIL)  # nested in the car: equal? must go deep
    assert prim("equal?")(a, b) is True
    b.car.car = 1  # one difference, near the top
    assert prim("equal?")(a, b) is False


@pytest.mark.parametrize(
    ("name", "arity"),
    [
        ("car", (1, 1)),
        ("cons", (2, 2)),
        ("list", (0, None)),
        ("append", (0, None)),
        ("member", (2, 3)),
        ("assoc", (2, 3)),
        ("make-list", (1, 2)),
        ("eq?", (2, 2)),
        ("boolean=?", (2, None)),
        ("cddddr", (1, 1)),
        ("not", (1, 1)),
    ],
)
def test_arity(name, arity):
    assert prim(name).arity == arity


def test_all_cxr_compositions_exist():
    import itertools

    lst = scm((((1, 2), 3), 4, 5, 6))
    for n in (2, 3, 4):
        for path in itertools.product("ad", repeat=n):
            name = f"c{''.join(path)}r"
            expected = lst
            for step in reversed(path):
                if type(expected).__name__ != "Pair":
                    break
                expected = expected.car if step == "a" else expected.cdr
            else:
                assert prim(name)(lst) is expected, name
