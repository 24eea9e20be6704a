"""R7RS-small §5: program structure (import, define, internal definitions, define-values, define-record-type)."""

from __future__ import annotations

import pytest

IMPORT = [
    ("(import (scheme base)) (+ 1 2)", "3"),
    ("(import (scheme base) (scheme write) (scheme char)) (char-upcase #\\a)", "#\\A"),
    ("(import (only (scheme base) car cdr)) (car '(1 2))", "1"),
    (
        "(import (prefix (scheme base) b:) (rename (scheme write) (display show))) 'accepted",
        "accepted",
    ),
    # import is ignored: everything stays available
    ("(import (only (scheme base) car)) (cdr '(1 2))", "(2)"),
    ("(import (scheme base)) (define x 1) (import (scheme lazy)) (force (delay x))", "1"),
]

DEFINE = [
    ("(define add3 (lambda (x) (+ x 3))) (add3 3)", "6"),
    ("(define first car) (first '(1 2))", "1"),
    ("(define (f . args) args) (f 1 2)", "(1 2)"),
    ("(define (f a . rest) (list a rest)) (f 1 2 3)", "(1 (2 3))"),
    ("(define (f) 'no-args) (f)", "no-args"),
    ("(define x 1) (define x 2) x", "2"),
    # a definition may be redone with a procedure and back
    ("(define (x) 1) (define x 5) x", "5"),
    # definitions of standard names only affect later references
    ("(define (square x) (* x x x)) (square 2)", "8"),
    ("(define (fact n) (if (= n 0) 1 (* n (fact (- n 1))))) (fact 20)", "2432902008176640000"),
    # a procedure body refers to a global defined after it
    ("(define (f) (g)) (define (g) 'g) (f)", "g"),
]

INTERNAL_DEFINES = [
    (
        (
            "(let ((x 5))"
            " (define foo (lambda (y) (bar x y)))"
            " (define bar (lambda (a b) (+ (* a b) a)))"
            " (foo (+ x 3)))"
        ),
        "45",
    ),
    # letrec* semantics: each initializer sees the earlier ones
    ("(define (f) (define a 1) (define b (+ a 1)) (list a b)) (f)", "(1 2)"),
    ("(define x 1) (define (f) (define x 2) x) (list (f) x)", "(2 1)"),
    (
        "(define (f) (define (even? n) (if (= n 0) #t (odd? (- n 1)))) (define (odd? n) (if (= n 0) #f (even? (- n 1)))) (even? 10)) (f)",
        "#t",
    ),
    ("(let () (begin (define a 1) (define b 2)) (+ a b))", "3"),
    ("(lambda () (define a 1) a) ((lambda () (define a 1) (define b 2) (* a b 10)))", "20"),
    ("(define (f) (define-values (q r) (floor/ 17 5)) (list q r)) (f)", "(3 2)"),
    # an internal definition shadows a global for the whole body
    ("(define y 'global) (define (f) (define (get) y) (define y 'local) (get)) (f)", "local"),
]

DEFINE_VALUES = [
    ("(define-values (x y) (exact-integer-sqrt 17)) (list x y)", "(4 1)"),
    ("(define-values (a . rest) (values 1 2 3)) (list a rest)", "(1 (2 3))"),
    ("(define-values all (values 1 2)) all", "(1 2)"),
    ("(define-values () (values)) 'ok", "ok"),
    ("(define-values (one) (values 1)) one", "1"),
    ("(define-values (x y) (values 'a 'b)) (define-values (x y) (values y x)) (list x y)", "(b a)"),
]

PARE = "(define-record-type <pare> (kons x y) pare? (x kar set-kar!) (y kdr)) "

RECORDS = [
    (PARE + "(pare? (kons 1 2))", "#t"),
    (PARE + "(pare? (cons 1 2))", "#f"),
    (PARE + "(kar (kons 1 2))", "1"),
    (PARE + "(kdr (kons 1 2))", "2"),
    (PARE + "(let ((k (kons 1 2))) (set-kar! k 3) (kar k))", "3"),
    (PARE + "(let ((k (kons 1 2))) (set-kar! k 3) (kdr k))", "2"),
    (
        PARE
        + "(let ((r (kons 1 2))) (list (vector? r) (pair? r) (procedure? r) (symbol? r) (string? r)))",
        "(#f #f #f #f #f)",
    ),
    (PARE + "(let ((r (kons 1 2))) (eqv? r r))", "#t"),
    # R7RS 6.1: equal? descends only into pairs, vectors, strings and bytevectors and
    # uses eqv? on anything else, records included (guile 3.0.8 compares fields: #t)
    (PARE + "(equal? (kons 1 2) (kons 1 2))", "#f"),
    (PARE + "(map kar (list (kons 1 2) (kons 3 4)))", "(1 3)"),
    (PARE + "(procedure? kons)", "#t"),
    # the constructor may take a subset of the fields, in any order
    (
        (
            "(define-record-type point (make-point x) point? (x point-x) (y point-y set-point-y!))"
            "(let ((p (make-point 1))) (set-point-y! p 5) (list (point-x p) (point-y p)))"
        ),
        "(1 5)",
    ),
    (
        (
            "(define-record-type p2 (make-p2 b a) p2? (a p2-a) (b p2-b))"
            "(let ((r (make-p2 1 2))) (list (p2-a r) (p2-b r)))"
        ),
        "(2 1)",
    ),
    # every record type is a new type
    (
        (
            "(define-record-type a (make-a) a?) (define-record-type b (make-b) b?)"
            "(list (a? (make-a)) (a? (make-b)) (b? (make-b)))"
        ),
        "(#t #f #t)",
    ),
    (
        (
            "(define-record-type t1 (make-t1 x) t1? (x t1-x))"
            "(define-record-type t2 (make-t2 x) t2? (x t2-x))"
            "(list (t1? (make-t2 1)) (t2? (make-t2 1)))"
        ),
        "(#f #t)",
    ),
    # records are mutable independently
    (
        PARE
        + "(define a (kons 1 2)) (define b (kons 1 2)) (set-kar! a 'changed) (list (kar a) (kar b))",
        "(changed 1)",
    ),
    # a record type may be defined in a body
    (
        "(define (f) (define-record-type cell (make-cell v) cell? (v cell-v)) (cell-v (make-cell 'in-body))) (f)",
        "in-body",
    ),
    # a record holding itself
    (PARE + "(let ((k (kons 1 2))) (set-kar! k k) (eq? (kar k) k))", "#t"),
]


@pytest.mark.parametrize("src, expected", IMPORT)
def test_import_is_accepted_and_ignored(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", DEFINE)
def test_define(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", INTERNAL_DEFINES)
def test_internal_definitions(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", DEFINE_VALUES)
def test_define_values(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", RECORDS)
def test_define_record_type(run, src, expected):
    assert run(src) == expected


def test_a_record_prints_somehow(run):
    # R7RS leaves the printed form of a record open; it only has to print
    text = run(PARE + "(kons 1 2)")
    assert isinstance(text, str) and text


def test_a_record_accessor_refuses_another_type(err):
    err(PARE + "(kar (cons 1 2))")


def test_a_record_modifier_refuses_another_type(err):
    err(
        PARE
        + "(define-record-type other (make-other x) other? (x other-x)) (set-kar! (make-other 1) 2)"
    )


def test_a_record_constructor_checks_its_arity(err):
    e = err(PARE + "(kons 1)")
    assert "wrong number of arguments" in e.message


def test_definitions_persist_across_eval_string_calls(interp):
    interp.eval_string("(define (twice x) (* 2 x))", source="<test>")
    interp.eval_string(
        "(define-syntax inc! (syntax-rules () ((_ v) (set! v (+ v 1)))))", source="<test>"
    )
    interp.eval_string("(define n (twice 5)) (inc! n)", source="<test>")
    assert interp.eval_string("n", source="<test>") == 11


def test_a_file_is_a_program(interp, tmp_path):
    path = tmp_path / "prog.scm"
    path.write_text(
        "(import (scheme base) (scheme write))\n"
        "(define-record-type account (make-account owner balance) account?\n"
        "  (owner account-owner) (balance account-balance set-account-balance!))\n"
        "(define (deposit! a n) (set-account-balance! a (+ (account-balance a) n)))\n"
        "(define acct (make-account 'ann 10))\n"
        "(deposit! acct 5)\n"
    )
    interp.load(str(path))
    assert interp.eval_string("(account-balance acct)", source="<test>") == 15
