"""R7RS 6.8 vectors and 6.9 bytevectors."""

from __future__ import annotations

import pytest
from scheme_cases import Ch, Sy, apply, check, check_error, prim, scm

VECTORS = [
    ("vector?", ([1],), True),
    ("vector?", ((1,),), False),
    ("vector?", ("a",), False),
    ("vector?", (b"",), False),
    ("make-vector", (2, Sy("a")), [Sy("a"), Sy("a")]),
    ("make-vector", (0,), []),
    ("vector", (1, "a", Ch("b")), [1, "a", Ch("b")]),
    ("vector", (), []),
    ("vector-length", ([1, 2, 3],), 3),
    ("vector-ref", ([1, 2, 3], 0), 1),
    ("vector->list", ([1, 2, 3],), (1, 2, 3)),
    ("vector->list", ([1, 2, 3], 1), (2, 3)),
    ("vector->list", ([1, 2, 3], 1, 2), (2,)),
    ("list->vector", ((1, (2,)),), [1, (2,)]),
    ("list->vector", ((),), []),
    ("vector-copy", ([1, 2, 3],), [1, 2, 3]),
    ("vector-copy", ([1, 2, 3], 1), [2, 3]),
    ("vector-copy", ([1, 2, 3], 1, 1), []),
    ("vector-append", ([1], [], [2, 3]), [1, 2, 3]),
    ("vector-append", (), []),
]

BYTEVECTORS = [
    ("bytevector?", (b"",), True),
    ("bytevector?", ([],), False),
    ("make-bytevector", (2, 7), b"\x07\x07"),
    ("make-bytevector", (3,), b"\x00\x00\x00"),
    ("bytevector", (1, 3, 255), b"\x01\x03\xff"),
    ("bytevector", (), b""),
    ("bytevector-length", (b"abc",), 3),
    ("bytevector-u8-ref", (b"\x05\x08", 1), 8),
    ("bytevector-copy", (b"\x01\x02\x03", 1), b"\x02\x03"),
    ("bytevector-copy", (b"\x01\x02\x03", 0, 2), b"\x01\x02"),
    ("bytevector-append", (b"\x00", b"", b"\x01\x02"), b"\x00\x01\x02"),
    ("utf8->string", (b"\xce\xbb",), "λ"),
    ("utf8->string", (b"abc", 1), "bc"),
    ("string->utf8", ("λ",), b"\xce\xbb"),
    ("string->utf8", ("abc", 1, 2), b"b"),
]


@pytest.mark.parametrize(("name", "args", "expected"), VECTORS + BYTEVECTORS)
def test_results(name, args, expected):
    check(name, args, expected)


@pytest.mark.parametrize(
    ("name", "args", "fragment"),
    [
        ("vector-ref", ([1, 2, 3], 5), "vector-ref: index 5 out of range for a vector of length 3"),
        ("vector-ref", ([1, 2, 3], -1), "out of range"),
        (
            "vector-ref",
            ([1], 0.0),
            "vector-ref: expected an exact integer index (argument 2), got 0.0",
        ),
        ("vector-ref", ([1], True), "got #t"),
        ("vector-ref", ((1,), 0), "vector-ref: expected a vector (argument 1), got (1)"),
        ("vector-set!", ([], 0, 1), "vector-set!: index 0 out of range for a vector of length 0"),
        ("vector-length", ("abc",), 'vector-length: expected a vector, got "abc"'),
        ("make-vector", (1.5,), "make-vector: expected an exact non-negative integer"),
        (
            "vector->list",
            ([1, 2], 3),
            "vector->list: start 3 out of range for a vector of length 2",
        ),
        ("vector->list", ([1, 2], 0, 3), "vector->list: end 3 out of range"),
        ("vector->list", ([1, 2], 2, 1), "start 2 out of range"),
        ("vector-copy!", ([1, 2], 1, [7, 8]), "vector-copy!: destination index 1 out of range"),
        ("vector-fill!", ([1, 2], 0, 0, 3), "out of range"),
        ("vector-append", ([1], (2,)), "vector-append: expected a vector (argument 2)"),
        ("list->vector", (5,), "list->vector: expected a proper list"),
        (
            "bytevector",
            (256,),
            "bytevector: expected an exact integer from 0 to 255 (argument 1), got 256",
        ),
        ("bytevector", (1, -1), "(argument 2), got -1"),
        ("make-bytevector", (2, 1.0), "make-bytevector: expected an exact integer from 0 to 255"),
        ("bytevector-u8-ref", (b"ab", 2), "bytevector-u8-ref: index 2 out of range"),
        (
            "bytevector-u8-set!",
            (b"ab", 0, 300),
            "bytevector-u8-set!: expected an exact integer from 0 to 255 (argument 3)",
        ),
        ("bytevector-copy!", (b"ab", 1, b"xyz"), "destination index 1 out of range"),
        ("utf8->string", (b"\xff",), "utf8->string: invalid UTF-8"),
        ("string->utf8", (b"abc",), "string->utf8: expected a string"),
        ("bytevector-length", ([1],), "expected a bytevector"),
    ],
)
def test_errors(name, args, fragment):
    check_error(name, args, fragment)


def test_vector_mutation():
    from grl.reader.datum import UNSPECIFIED

    v = scm([1, 2, 3, 4, 5])
    assert prim("vector-set!")(v, 0, 10) is UNSPECIFIED
    assert v == [10, 2, 3, 4, 5]
    prim("vector-fill!")(v, 0, 3)
    assert v == [10, 2, 3, 0, 0]
    prim("vector-fill!")(v, 7)
    assert v == [7] * 5
    w = scm([1, 2, 3, 4, 5])
    prim("vector-copy!")(w, 0, w, 2)  # overlapping: R7RS says as if through a copy
    assert w == [3, 4, 5, 4, 5]
    w = scm([1, 2, 3, 4, 5])
    prim("vector-copy!")(w, 2, w, 0, 3)
    assert w == [1, 2, 1, 2, 3]
    original = scm([1, 2])
    copy = prim("vector-copy")(original)
    copy[0] = 99
    assert original == [1, 2]


def test_bytevector_mutation():
    b = scm(b"\x01\x02\x03\x04")
    prim("bytevector-u8-set!")(b, 0, 255)
    assert b == bytearray(b"\xff\x02\x03\x04")
    prim("bytevector-copy!")(b, 1, scm(b"\x09\x08\x07"), 1)
    assert b == bytearray(b"\xff\x08\x07\x04")
    copy = prim("bytevector-copy")(b)
    copy[0] = 0
    assert b[0] == 255


def test_make_vector_elements_are_shared_values():
    v = apply("make-vector", (3, "x"))
    assert v[0] is v[2]  # one fill object, as R7RS says


@pytest.mark.parametrize(
    ("name", "arity"),
    [
        ("vector", (0, None)),
        ("make-vector", (1, 2)),
        ("vector-ref", (2, 2)),
        ("vector-copy!", (3, 5)),
        ("vector-fill!", (2, 4)),
        ("vector->list", (1, 3)),
        ("bytevector-copy!", (3, 5)),
        ("utf8->string", (1, 3)),
        ("bytevector", (0, None)),
    ],
)
def test_arity(name, arity):
    assert prim(name).arity == arity
