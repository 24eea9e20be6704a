"""R7RS-small §6.1: equivalence predicates (eqv?, eq?, equal?)."""

from __future__ import annotations

import pytest

EQV = [
    ("(eqv? 'a 'a)", "#t"),
    ("(eqv? 'a 'b)", "#f"),
    ("(eqv? 2 2)", "#t"),
    ("(eqv? 2 2.0)", "#f"),
    ("(eqv? 2.0 2)", "#f"),
    ("(eqv? '() '())", "#t"),
    ("(eqv? 100000000 100000000)", "#t"),
    ("(eqv? 100000000000000000000 100000000000000000000)", "#t"),
    ("(eqv? 0.0 +nan.0)", "#f"),
    ("(eqv? (cons 1 2) (cons 1 2))", "#f"),
    ("(eqv? (lambda () 1) (lambda () 2))", "#f"),
    ("(let ((p (lambda (x) x))) (eqv? p p))", "#t"),
    ("(eqv? #f 'nil)", "#f"),
    # booleans are not numbers (a Python host must not confuse True with 1)
    ("(eqv? #t 1)", "#f"),
    ("(eqv? 1 #t)", "#f"),
    ("(eqv? #f 0)", "#f"),
    ("(eqv? #t #t)", "#t"),
    ("(eqv? 1/2 1/2)", "#t"),
    ("(eqv? 1/2 0.5)", "#f"),
    ("(eqv? 1.5 1.5)", "#t"),
    # 0.0 and -0.0 differ: (/ 1 0.0) and (/ 1 -0.0) tell them apart
    ("(eqv? 0.0 -0.0)", "#f"),
    ("(eqv? #\\a #\\a)", "#t"),
    ("(eqv? #\\a #\\A)", "#f"),
    ('(eqv? "" \'a)', "#f"),
    ('(let ((s "abc")) (eqv? s s))', "#t"),
    ("(eqv? (string #\\a) (string #\\a))", "#f"),
    ("(let ((v (vector 1))) (eqv? v v))", "#t"),
    ("(eqv? (vector 1) (vector 1))", "#f"),
    ("(eqv? car car)", "#t"),
    ('(eqv? \'abc (string->symbol "abc"))', "#t"),
    (
        (
            "(define gen-counter (lambda () (let ((n 0)) (lambda () (set! n (+ n 1)) n))))"
            "(let ((g (gen-counter))) (eqv? g g))"
        ),
        "#t",
    ),
    (
        (
            "(define gen-counter (lambda () (let ((n 0)) (lambda () (set! n (+ n 1)) n))))"
            "(eqv? (gen-counter) (gen-counter))"
        ),
        "#f",
    ),
    ("(let ((x '(a))) (eqv? x x))", "#t"),
]

EQ = [
    ("(eq? 'a 'a)", "#t"),
    ("(eq? (list 'a) (list 'a))", "#f"),
    ("(eq? '() '())", "#t"),
    ("(eq? car car)", "#t"),
    ("(let ((x '(a))) (eq? x x))", "#t"),
    ("(let ((x '#())) (eq? x x))", "#t"),
    ("(let ((p (lambda (x) x))) (eq? p p))", "#t"),
    ("(eq? #t #t)", "#t"),
    ("(eq? #f #f)", "#t"),
    ("(eq? #t 1)", "#f"),
    ('(eq? \'abc (string->symbol "abc"))', "#t"),
    ("(eq? 'abc 'ABC)", "#f"),
    ('(eq? (string->symbol "x y") (string->symbol "x y"))', "#t"),
    ("(eq? (cons 1 2) (cons 1 2))", "#f"),
]

EQUAL = [
    ("(equal? 'a 'a)", "#t"),
    ("(equal? '(a) '(a))", "#t"),
    ("(equal? '(a (b) c) '(a (b) c))", "#t"),
    ('(equal? "abc" "abc")', "#t"),
    ('(equal? "abc" "abC")', "#f"),
    ("(equal? 2 2)", "#t"),
    ("(equal? 2 2.0)", "#f"),
    ("(equal? (make-vector 5 'a) (make-vector 5 'a))", "#t"),
    ("(equal? (make-vector 3 'a) #(a a a))", "#t"),
    ("(equal? #(1 2) #(1 2 3))", "#f"),
    ("(equal? '#u8(1 2) (bytevector 1 2))", "#t"),
    ("(equal? #u8(1 2) #u8(1 3))", "#f"),
    ("(equal? #\\a #\\a)", "#t"),
    ("(equal? '(1 . 2) (cons 1 2))", "#t"),
    ("(equal? '(1 2) '(1 2 3))", "#f"),
    ("(equal? '(1 2 3) '(1 2))", "#f"),
    ('(equal? #(1 (2 "x")) (vector 1 (list 2 "x")))', "#t"),
    ("(equal? 1 #t)", "#f"),
    ("(equal? '(#t) '(1))", "#f"),
    ('(equal? (string #\\a) "a")', "#t"),
    ("(equal? '() '())", "#t"),
    ("(equal? '() '(a))", "#f"),
    ("(equal? #() #())", "#t"),
    ('(equal? "" "")', "#t"),
    ("(equal? '(a . #(b \"c\")) (cons 'a (vector 'b (string #\\c))))", "#t"),
    ("(equal? (lambda (x) x) (lambda (y) y))", "#f"),
    ("(let ((f car)) (equal? f car))", "#t"),
    ("(equal? 1/2 (/ 2 4))", "#t"),
    ("(equal? '(1 2.0) '(1 2))", "#f"),
    # a vector is not a list with the same elements
    ("(equal? #(1 2) '(1 2))", "#f"),
    ('(equal? "a" #\\a)', "#f"),
    ('(equal? \'a "a")', "#f"),
]


@pytest.mark.parametrize("src, expected", EQV)
def test_eqv(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", EQ)
def test_eq(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", EQUAL)
def test_equal(run, src, expected):
    assert run(src) == expected
