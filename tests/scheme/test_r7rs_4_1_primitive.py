"""R7RS-small §4.1: primitive expression types (variables, quote, calls, lambda, if, set!, include)."""

from __future__ import annotations

import pytest

VARIABLES = [
    ("(define x 28) x", "28"),
    ("(define x 28) (define y x) (set! x 1) y", "28"),
    ("(define long-name->with?odd*chars! 5) long-name->with?odd*chars!", "5"),
]

QUOTE = [
    ("(quote a)", "a"),
    ("(quote #(a b c))", "#(a b c)"),
    ("(quote (+ 1 2))", "(+ 1 2)"),
    ("'a", "a"),
    ("'#(a b c)", "#(a b c)"),
    ("'()", "()"),
    ("'(+ 1 2)", "(+ 1 2)"),
    ("'(1 . 2)", "(1 . 2)"),
    ("'(1 (2 3) . 4)", "(1 (2 3) . 4)"),
    # ''a is the list (quote a); how a printer abbreviates it is not fixed, so look inside
    ("(car ''a)", "quote"),
    ("(cadr ''a)", "a"),
    ("(length '(quote a))", "2"),
    ("(eq? (car ''a) 'quote)", "#t"),
    ('\'"abc"', '"abc"'),
    ('"abc"', '"abc"'),
    ("'145932", "145932"),
    ("145932", "145932"),
    ("'#t", "#t"),
    ("#t", "#t"),
    ("#f", "#f"),
    ("#\\a", "#\\a"),
    ("'#\\a", "#\\a"),
    # vectors and bytevectors are self-evaluating in R7RS
    ("#(a 10)", "#(a 10)"),
    ("#u8(1 2 255)", "#u8(1 2 255)"),
    ("(quote nil)", "nil"),
]

CALLS = [
    ("(+ 3 4)", "7"),
    ("((if #f + *) 3 4)", "12"),
    ("((lambda () 42))", "42"),
    ("(define (f) car) ((f) '(1 2))", "1"),
    # operands are all evaluated, whatever their order
    ("(define n 0) (define (bump!) (set! n (+ n 1)) n) (+ (bump!) (bump!) (bump!)) n", "3"),
]

LAMBDA = [
    ("((lambda (x) (+ x x)) 4)", "8"),
    ("(define reverse-subtract (lambda (x y) (- y x))) (reverse-subtract 7 10)", "3"),
    ("(define add4 (let ((x 4)) (lambda (y) (+ x y)))) (add4 6)", "10"),
    ("((lambda x x) 3 4 5 6)", "(3 4 5 6)"),
    ("((lambda x x))", "()"),
    ("((lambda (x y . z) z) 3 4 5 6)", "(5 6)"),
    ("((lambda (x y . z) z) 3 4)", "()"),
    ("((lambda (x y . z) (list x y)) 3 4 5)", "(3 4)"),
    ("(procedure? (lambda (x) (+ x x)))", "#t"),
    # the body is a sequence; the value is the last expression's
    ("((lambda () 1 2 3))", "3"),
    # internal definitions at the start of a lambda body
    ("((lambda (x) (define y (* x 2)) (+ x y)) 5)", "15"),
    # closures capture their own mutable state
    (
        (
            "(define (make-counter) (let ((n 0)) (lambda () (set! n (+ n 1)) n)))"
            "(define c1 (make-counter)) (define c2 (make-counter))"
            "(c1) (c1) (c2) (list (c1) (c2))"
        ),
        "(3 2)",
    ),
    # lexical, not dynamic, scope
    ("(define x 'global) (define (get) x) (let ((x 'local)) (get))", "global"),
    ("(define (f x) (lambda (y) (list x y))) ((f 1) 2)", "(1 2)"),
    # the rest list is a fresh list
    ("(define (f . args) (set-car! args 99) args) (define l (list 1 2)) (apply f l) l", "(1 2)"),
]

IF = [
    ("(if (> 3 2) 'yes 'no)", "yes"),
    ("(if (> 2 3) 'yes 'no)", "no"),
    ("(if (> 3 2) (- 3 2) (+ 3 2))", "1"),
    # only #f is false
    ("(if '() 'true 'false)", "true"),
    ("(if 0 'true 'false)", "true"),
    ("(if \"\" 'true 'false)", "true"),
    ("(if #f 'true 'false)", "false"),
    # one-armed if
    ("(if #t 'x)", "x"),
    ("(define x 1) (if #f (set! x 2)) x", "1"),
    ("(define x 1) (if #t (set! x 2)) x", "2"),
    # only the chosen branch is evaluated
    ("(define x 0) (if #t 'a (set! x 1)) x", "0"),
]

SET = [
    ("(define x 2) (+ x 1)", "3"),
    ("(define x 2) (set! x 4) (+ x 1)", "5"),
    ("(define (f) (let ((v 1)) (set! v (+ v 10)) v)) (f)", "11"),
    ("(define x 1) (define (g) (set! x 'changed)) (g) x", "changed"),
    ("(let ((x 1)) (let ((f (lambda () x))) (set! x 2) (f)))", "2"),
]


@pytest.mark.parametrize("src, expected", VARIABLES)
def test_variable_reference(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", QUOTE)
def test_quote_and_literals(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", CALLS)
def test_procedure_call(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", LAMBDA)
def test_lambda(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", IF)
def test_if(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", SET)
def test_set(run, src, expected):
    assert run(src) == expected


def test_set_of_an_unbound_variable_is_an_error(err):
    # R7RS: "it is an error" to set! a variable that is not bound
    err("(set! surely-not-bound-anywhere 1)")


def test_quote_returns_the_same_object_each_time(run):
    assert run("(define (f) '(a b)) (eq? (f) (f))") == "#t"


# ---- include ------------------------------------------------------------------


def _load(interp, path):
    interp.load(str(path))


def test_include_defines_at_top_level(interp, tmp_path):
    (tmp_path / "defs.scm").write_text("(define inc-a 42)\n(define (inc-f x) (* x 2))\n")
    main = tmp_path / "main.scm"
    main.write_text('(include "defs.scm")\n(define inc-b (inc-f inc-a))\n')
    _load(interp, main)
    assert interp.eval_string("inc-b", source="<test>") == 84


def test_include_is_relative_to_the_including_file_not_the_cwd(interp, tmp_path, monkeypatch):
    sub = tmp_path / "sub"
    sub.mkdir()
    (sub / "part.scm").write_text("(define where 'sub)\n")
    (tmp_path / "part.scm").write_text("(define where 'top)\n")
    (sub / "main.scm").write_text('(include "part.scm")\n')
    monkeypatch.chdir(tmp_path)
    _load(interp, sub / "main.scm")
    from grl.reader import write_string

    assert write_string(interp.eval_string("where", source="<test>")) == "sub"


def test_nested_include_is_relative_to_the_file_that_includes(interp, tmp_path, monkeypatch):
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "b").mkdir()
    (tmp_path / "a" / "one.scm").write_text('(include "b/two.scm")\n(define one 1)\n')
    (tmp_path / "a" / "b" / "two.scm").write_text("(define two 2)\n")
    (tmp_path / "main.scm").write_text('(include "a/one.scm")\n')
    monkeypatch.chdir(tmp_path / "a" / "b")
    _load(interp, tmp_path / "main.scm")
    assert interp.eval_string("(+ one two)", source="<test>") == 3


def test_include_several_files_in_order(interp, tmp_path):
    (tmp_path / "x.scm").write_text("(define acc '(x))\n")
    (tmp_path / "y.scm").write_text("(set! acc (cons 'y acc))\n")
    (tmp_path / "main.scm").write_text('(include "x.scm" "y.scm")\n')
    _load(interp, tmp_path / "main.scm")
    from grl.reader import write_string

    assert write_string(interp.eval_string("acc", source="<test>")) == "(y x)"


def test_include_in_a_body_is_a_begin_of_the_file(interp, tmp_path):
    (tmp_path / "body.scm").write_text("(define k 10)\n(* k k)\n")
    (tmp_path / "main.scm").write_text('(define (f) (include "body.scm"))\n(define r (f))\n')
    _load(interp, tmp_path / "main.scm")
    assert interp.eval_string("r", source="<test>") == 100


def test_include_ci_folds_case(interp, tmp_path):
    (tmp_path / "loud.scm").write_text("(DEFINE LOUD-VALUE 7)\n")
    (tmp_path / "main.scm").write_text('(include-ci "loud.scm")\n')
    _load(interp, tmp_path / "main.scm")
    assert interp.eval_string("loud-value", source="<test>") == 7


def test_load_defines_every_form_of_the_file(interp, tmp_path):
    path = tmp_path / "prog.scm"
    path.write_text("; a comment\n(define a 1)\n(define (twice x) (* 2 x))\n(define b (twice a))\n")
    _load(interp, path)
    assert interp.eval_string("(+ a b)", source="<test>") == 3
