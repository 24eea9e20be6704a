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
    ("(equal? 1+2i (make-rectangular 1 2))", "#t"),
    ("(equal? 1.0+2.0i 1+2i)", "#f"),  # eqv? tells exact from inexact
]

# (ring n k): the list 0 ... n-1 made circular, with element k replaced by z
_RING = (
    "(define (ring n k) (let ((l (let build ((i (- n 1)) (acc '()))"
    " (if (< i 0) acc (build (- i 1) (cons (if (eqv? i k) 'z i) acc))))))"
    " (let walk ((p l)) (if (null? (cdr p)) (set-cdr! p l) (walk (cdr p)))) l)) "
)

# R7RS 6.1: equal? always terminates, even on circular structures; two structures are
# equal when their (infinite) unfoldings are
CIRCULAR = [
    ("(equal? '#0=(a . #0#) '#1=(a . #1#))", "#t"),
    ("(equal? '#0=(a . #0#) '#1=(a a . #1#))", "#t"),
    ("(equal? '#0=(a b . #0#) '#1=(a b a . #1#))", "#f"),
    ("(equal? '#0=(a . #0#) '(a a a))", "#f"),
    ("(equal? '#0=#(1 #0#) '#1=#(1 #(1 #1#)))", "#t"),
    ("(equal? '#0=#(1 #0#) '#1=#(1 #(2 #1#)))", "#f"),
    ("(equal? '#0=((#0#) . 1) '#1=((#1#) . 1))", "#t"),
    (
        "(let ((x (list 1 2)) (y (list 1 2 1 2)))"
        " (set-cdr! (cdr x) x) (set-cdr! (cdddr y) y) (equal? x y))",
        "#t",
    ),
    (
        "(let ((x (list 1 2)) (y (list 1 2 1 3)))"
        " (set-cdr! (cdr x) x) (set-cdr! (cdddr y) y) (equal? x y))",
        "#f",
    ),
    # a long circular list that differs only far along: the cycle check starts late
    (_RING + "(equal? (ring 5000 #f) (ring 5000 #f))", "#t"),
    (_RING + "(equal? (ring 5000 #f) (ring 5000 4000))", "#f"),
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


@pytest.mark.parametrize("src, expected", CIRCULAR)
def test_equal_terminates_on_circular_structures(run, src, expected):
    assert run(src) == expected
