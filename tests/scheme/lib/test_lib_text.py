"""R7RS 6.6 characters and 6.7 strings."""

from __future__ import annotations

import pytest
from scheme_cases import Ch, Sy, apply, check, check_error, prim, scm

CHARS = [
    ("char?", (Ch("a"),), True),
    ("char?", ("a",), False),
    ("char=?", (Ch("a"), Ch("a")), True),
    ("char=?", (Ch("a"), Ch("a"), Ch("b")), False),
    ("char<?", (Ch("a"), Ch("b"), Ch("c")), True),
    ("char<?", (Ch("a"), Ch("a")), False),
    ("char>?", (Ch("b"), Ch("a")), True),
    ("char<=?", (Ch("a"), Ch("a"), Ch("b")), True),
    ("char>=?", (Ch("a"), Ch("b")), False),
    ("char-ci=?", (Ch("a"), Ch("A")), True),
    ("char-ci<?", (Ch("a"), Ch("B")), True),
    ("char-ci>?", (Ch("Z"), Ch("a")), True),
    ("char-ci=?", (Ch("ß"), Ch("ß")), True),
    ("char-alphabetic?", (Ch("a"),), True),
    ("char-alphabetic?", (Ch("λ"),), True),
    ("char-alphabetic?", (Ch("1"),), False),
    ("char-numeric?", (Ch("7"),), True),
    ("char-numeric?", (Ch("٣"),), True),
    ("char-numeric?", (Ch("²"),), False),
    ("char-whitespace?", (Ch(" "),), True),
    ("char-whitespace?", (Ch("\t"),), True),
    ("char-whitespace?", (Ch("\u00a0"),), True),
    ("char-whitespace?", (Ch("a"),), False),
    ("char-upper-case?", (Ch("A"),), True),
    ("char-upper-case?", (Ch("a"),), False),
    ("char-lower-case?", (Ch("a"),), True),
    ("char-lower-case?", (Ch("3"),), False),
    ("digit-value", (Ch("3"),), 3),
    ("digit-value", (Ch("٤"),), 4),
    ("digit-value", (Ch("a"),), False),
    ("char->integer", (Ch("A"),), 65),
    ("char->integer", (Ch("λ"),), 955),
    ("integer->char", (97,), Ch("a")),
    ("integer->char", (0x1F600,), Ch("\U0001f600")),
    ("char-upcase", (Ch("a"),), Ch("A")),
    ("char-upcase", (Ch("λ"),), Ch("Λ")),
    ("char-upcase", (Ch("ß"),), Ch("ß")),
    ("char-upcase", (Ch("1"),), Ch("1")),
    ("char-downcase", (Ch("A"),), Ch("a")),
    ("char-foldcase", (Ch("A"),), Ch("a")),
    ("char-foldcase", (Ch("Σ"),), Ch("σ")),
    ("char-foldcase", (Ch("ß"),), Ch("ß")),
]

STRINGS = [
    ("string?", ("a",), True),
    ("string?", (Sy("a"),), False),
    ("string?", (Ch("a"),), False),
    ("make-string", (3, Ch("x")), "xxx"),
    ("make-string", (0,), ""),
    ("make-string", (2,), "  "),
    ("string", (Ch("a"), Ch("b")), "ab"),
    ("string", (), ""),
    ("string-length", ("abc",), 3),
    ("string-length", ("λ😀",), 2),
    ("string-ref", ("abc", 1), Ch("b")),
    ("string=?", ("ab", "ab", "ab"), True),
    ("string=?", ("ab", "aB"), False),
    ("string<?", ("abc", "abd"), True),
    ("string<?", ("ab", "abc"), True),
    ("string<?", ("b", "abc"), False),
    ("string>?", ("b", "a"), True),
    ("string<=?", ("a", "a", "b"), True),
    ("string>=?", ("a", "b"), False),
    ("string-ci=?", ("Strasse", "STRASSE"), True),
    ("string-ci=?", ("Straße", "STRASSE"), True),
    ("string-ci<?", ("apple", "Banana"), True),
    ("string-ci>?", ("apple", "Banana"), False),
    ("substring", ("hello", 1, 3), "el"),
    ("substring", ("hello", 2), "llo"),
    ("substring", ("hello", 5, 5), ""),
    ("string-append", ("ab", "", "cd"), "abcd"),
    ("string-append", (), ""),
    ("string->list", ("abc",), (Ch("a"), Ch("b"), Ch("c"))),
    ("string->list", ("abc", 1), (Ch("b"), Ch("c"))),
    ("string->list", ("abc", 1, 2), (Ch("b"),)),
    ("list->string", ((Ch("a"), Ch("b")),), "ab"),
    ("list->string", ((),), ""),
    ("string-copy", ("abc",), "abc"),
    ("string-copy", ("abcde", 1, 3), "bc"),
    ("string-upcase", ("straße",), "STRASSE"),
    ("string-downcase", ("ABC",), "abc"),
    ("string-foldcase", ("Straße",), "strasse"),
    ("string->vector", ("ab",), [Ch("a"), Ch("b")]),
    ("string->vector", ("abc", 2), [Ch("c")]),
    ("vector->string", ([Ch("a"), Ch("b")],), "ab"),
    ("vector->string", ([Ch("a"), Ch("b"), Ch("c")], 1, 2), "b"),
]


@pytest.mark.parametrize(("name", "args", "expected"), CHARS + STRINGS)
def test_results(name, args, expected):
    check(name, args, expected)


@pytest.mark.parametrize(
    ("name", "args", "fragment"),
    [
        ("char=?", (Ch("a"), "a"), 'char=?: expected a character (argument 2), got "a"'),
        ("char-upcase", (97,), "char-upcase: expected a character, got 97"),
        ("char->integer", ("a",), "expected a character"),
        ("integer->char", (0xD800,), "integer->char: 55296 out of range"),
        ("integer->char", (-1,), "out of range"),
        ("integer->char", (0x110000,), "out of range"),
        ("integer->char", (97.0,), "an exact integer"),
        ("string-ref", ("abc", 3), "string-ref: index 3 out of range for a string of length 3"),
        ("string-ref", ("abc", -1), "string-ref: index -1 out of range"),
        ("string-ref", ("abc", 1.0), "string-ref: expected an exact integer index (argument 2)"),
        ("string-ref", (Sy("abc"), 0), "string-ref: expected a string (argument 1), got abc"),
        ("string-set!", ("abc", 5, Ch("x")), "string-set!: index 5 out of range"),
        ("string-set!", ("abc", 0, "x"), "string-set!: expected a character (argument 3)"),
        ("substring", ("hello", 2, 9), "substring: end 9 out of range for a string of length 5"),
        ("substring", ("hello", 3, 2), "substring: start 3 out of range"),
        ("substring", ("hello", -1, 2), "out of range"),
        ("string-copy", ("abc", 4), "out of range"),
        ("string-append", ("a", Ch("b")), "string-append: expected a string (argument 2)"),
        ("list->string", ((Ch("a"), 1),), "list->string: expected a list of characters"),
        ("list->string", ("ab",), "list->string: expected a proper list"),
        ("string<?", ("a", 1), "string<?: expected a string (argument 2)"),
        ("make-string", (-1,), "make-string: expected an exact non-negative integer"),
        ("make-string", (2, "x"), "make-string: expected a character (argument 2)"),
        ("string-copy!", ("abc", 2, "xyz"), "string-copy!: destination index 2 out of range"),
        ("string-fill!", ("abc", Ch("x"), 0, 4), "string-fill!: end 4 out of range"),
        ("vector->string", ([1],), "vector->string: expected a vector of characters"),
    ],
)
def test_errors(name, args, fragment):
    check_error(name, args, fragment)


def test_string_mutation():
    s = scm("hello")
    assert apply("string-set!", (s, 0, Ch("j"))) is prim("string-set!")(s, 4, scm(Ch("y")))
    assert s.s == "jelly"
    prim("string-fill!")(s, scm(Ch("z")), 3)
    assert s.s == "jelzz"
    prim("string-fill!")(s, scm(Ch("-")))
    assert s.s == "-----"
    to = scm("abcde")
    prim("string-copy!")(to, 1, scm("XYZ"), 1)
    assert to.s == "aYZde"
    prim("string-copy!")(to, 0, to, 2, 5)  # overlapping source and destination
    assert to.s == "Zdede"


def test_results_are_fresh_strings():
    s = scm("abc")
    for name, args in (
        ("string-copy", (s,)),
        ("substring", (s, 0, 3)),
        ("string-append", (s,)),
        ("string-downcase", (s,)),
        ("string-foldcase", (s,)),
    ):
        result = prim(name)(*args)
        assert result is not s and result.s == "abc"
        result.s = "changed"
        assert s.s == "abc"


def test_setters_return_unspecified():
    from grl.reader.datum import UNSPECIFIED

    s = scm("abc")
    assert prim("string-set!")(s, 0, scm(Ch("x"))) is UNSPECIFIED
    assert prim("string-fill!")(s, scm(Ch("x"))) is UNSPECIFIED
    assert prim("string-copy!")(s, 0, scm("y")) is UNSPECIFIED


@pytest.mark.parametrize(
    ("name", "arity"),
    [
        ("char=?", (1, None)),
        ("char-ci<?", (1, None)),
        ("string=?", (1, None)),
        ("string", (0, None)),
        ("substring", (2, 3)),
        ("string-copy", (1, 3)),
        ("string-copy!", (3, 5)),
        ("string-fill!", (2, 4)),
        ("make-string", (1, 2)),
        ("string->list", (1, 3)),
        ("digit-value", (1, 1)),
    ],
)
def test_arity(name, arity):
    assert prim(name).arity == arity
