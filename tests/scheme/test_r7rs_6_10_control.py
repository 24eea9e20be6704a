"""R7RS-small §6.10: control features (procedure?, apply, map family, call/cc, values, dynamic-wind)."""

from __future__ import annotations

import pytest

PROCEDURES = [
    ("(procedure? car)", "#t"),
    ("(procedure? 'car)", "#f"),
    ("(procedure? (lambda (x) (* x x)))", "#t"),
    ("(procedure? '(lambda (x) (* x x)))", "#f"),
    ("(call-with-current-continuation procedure?)", "#t"),
    ("(procedure? (make-parameter 1))", "#t"),
    ("(procedure? #(1))", "#f"),
]

APPLY = [
    ("(apply + (list 3 4))", "7"),
    ("(apply + 1 2 '(3 4))", "10"),
    ("(apply list '())", "()"),
    ("(apply max '(1 5 3))", "5"),
    ("(apply apply (list + (list 1 2)))", "3"),
    (
        "(define compose (lambda (f g) (lambda args (f (apply g args))))) ((compose sqrt *) 12 75)",
        "30",
    ),
    ("(apply (lambda (a . r) (list a r)) 1 '(2 3))", "(1 (2 3))"),
    ("(apply vector 'a '(b c))", "#(a b c)"),
]

MAP = [
    ("(map cadr '((a b) (d e) (g h)))", "(b e h)"),
    ("(map (lambda (n) (expt n n)) '(1 2 3 4 5))", "(1 4 27 256 3125)"),
    ("(map + '(1 2 3) '(10 20 30))", "(11 22 33)"),
    ("(map + '(1 2 3) '(10 20))", "(11 22)"),
    ("(map + '(1) '(10 20 30))", "(11)"),
    ("(map (lambda (x y z) (+ x y z)) '(1 2) '(10 20) '(100 200))", "(111 222)"),
    ("(map car '())", "()"),
    ("(map + '(1) '())", "()"),
    # map stops at the shortest list, even when another one is circular
    ("(let ((c (list 0))) (set-cdr! c c) (map + '(1 2 3) c))", "(1 2 3)"),
    ("(let ((count 0)) (length (map (lambda (x) (set! count (+ count 1)) count) '(a b))))", "2"),
    ("(map (lambda (x) (* x x)) (list 1 2 3))", "(1 4 9)"),
    ('(string-map char-foldcase "AbdEgH")', '"abdegh"'),
    ('(string-map (lambda (c) (integer->char (+ 1 (char->integer c)))) "HAL")', '"IBM"'),
    (
        "(string-map (lambda (c k) ((if (eqv? k #\\u) char-upcase char-downcase) c))"
        ' "studlycaps xxx" "ululululul")',
        '"StUdLyCaPs"',
    ),
    ('(string-map char-upcase "")', '""'),
    ("(vector-map cadr '#((a b) (d e) (g h)))", "#(b e h)"),
    ("(vector-map (lambda (n) (expt n n)) '#(1 2 3 4 5))", "#(1 4 27 256 3125)"),
    ("(vector-map + '#(1 2) '#(10 20))", "#(11 22)"),
    ("(vector-map + #(1 2 3) #(10 20))", "#(11 22)"),
    ("(vector-map + #())", "#()"),
]

FOR_EACH = [
    (
        "(let ((v (make-vector 5))) (for-each (lambda (i) (vector-set! v i (* i i))) '(0 1 2 3 4)) v)",
        "#(0 1 4 9 16)",
    ),
    # for-each goes from left to right
    ("(let ((acc '())) (for-each (lambda (x) (set! acc (cons x acc))) '(1 2 3)) acc)", "(3 2 1)"),
    (
        "(let ((acc '())) (for-each (lambda (a b) (set! acc (cons (+ a b) acc))) '(1 2 3) '(10 20)) acc)",
        "(22 11)",
    ),
    ("(let ((n 0)) (for-each (lambda (x) (set! n (+ n 1))) '()) n)", "0"),
    (
        '(let ((v \'())) (string-for-each (lambda (c) (set! v (cons (char->integer c) v))) "abcde") v)',
        "(101 100 99 98 97)",
    ),
    # several strings, stopping at the shortest (R7RS; guile's SRFI-13 version takes indices)
    (
        '(let ((v \'())) (string-for-each (lambda (a b) (set! v (cons (string a b) v))) "abc" "xy") v)',
        '("by" "ax")',
    ),
    (
        "(let ((v (make-list 5))) (vector-for-each (lambda (i) (list-set! v i (* i i))) '#(0 1 2 3 4)) v)",
        "(0 1 4 9 16)",
    ),
    (
        "(let ((acc '())) (vector-for-each (lambda (a b) (set! acc (cons (* a b) acc))) #(1 2 3) #(10 20)) acc)",
        "(40 10)",
    ),
]

CALL_CC = [
    (
        "(call-with-current-continuation (lambda (exit)"
        " (for-each (lambda (x) (if (negative? x) (exit x))) '(54 0 37 -3 245 19)) #t))",
        "-3",
    ),
    (
        "(define list-length (lambda (obj) (call-with-current-continuation (lambda (return)"
        " (letrec ((r (lambda (obj) (cond ((null? obj) 0) ((pair? obj) (+ (r (cdr obj)) 1))"
        " (else (return #f)))))) (r obj))))))"
        "(list (list-length '(1 2 3 4)) (list-length '(a b . c)))",
        "(4 #f)",
    ),
    ("(call/cc (lambda (k) 1))", "1"),
    ("(+ 1 (call/cc (lambda (k) (+ 10 (k 1)))))", "2"),
    ("(call-with-values (lambda () (call/cc (lambda (k) (k 1 2)))) list)", "(1 2)"),
    # escaping from for-each stops it early
    (
        "(let ((seen '())) (call/cc (lambda (k) (for-each (lambda (x) (if (> x 2) (k 'done))"
        " (set! seen (cons x seen))) '(1 2 3 4)))) seen)",
        "(2 1)",
    ),
    (
        "(call/cc (lambda (k) (map (lambda (x) (if (= x 2) (k 'escaped-map) x)) '(1 2 3))))",
        "escaped-map",
    ),
    # escaping from deep inside nested procedure calls
    (
        "(define (search tree k) (cond ((null? tree) #f) ((pair? tree) (search (car tree) k) (search (cdr tree) k))"
        " ((eq? tree 'needle) (k 'found)) (else #f)))"
        "(call/cc (lambda (k) (search '(a (b (c needle)) d) k) 'not-found))",
        "found",
    ),
    # a continuation stored and called later, while its extent is still live
    ("(define saved #f) (+ 100 (call/cc (lambda (k) (set! saved k) (saved 5))))", "105"),
    (
        "(call-with-current-continuation (lambda (k) (dynamic-wind (lambda () #f) (lambda () (k 'out)) (lambda () #f))))",
        "out",
    ),
]

VALUES = [
    ("(call-with-values (lambda () (values 4 5)) (lambda (a b) b))", "5"),
    ("(call-with-values * -)", "-1"),
    ("(call-with-values (lambda () (values)) list)", "()"),
    ("(call-with-values (lambda () 5) list)", "(5)"),
    ("(call-with-values (lambda () (values 1 2 3)) +)", "6"),
    ("(call-with-values (lambda () (values 1 2)) cons)", "(1 . 2)"),
    ("(+ 1 (values 2))", "3"),
]

DYNAMIC_WIND = [
    ("(dynamic-wind (lambda () #f) (lambda () 'v) (lambda () #f))", "v"),
    (
        "(let ((log '())) (dynamic-wind (lambda () (set! log (cons 'before log)))"
        " (lambda () (set! log (cons 'during log))) (lambda () (set! log (cons 'after log)))) (reverse log))",
        "(before during after)",
    ),
    # escaping from the thunk runs the after thunk
    (
        "(let ((log '())) (define (note x) (set! log (cons x log)))"
        " (call/cc (lambda (k) (dynamic-wind (lambda () (note 'before))"
        " (lambda () (note 'during) (k 'escaped) (note 'not-reached)) (lambda () (note 'after)))))"
        " (reverse log))",
        "(before during after)",
    ),
    (
        "(let ((log '())) (define (note x) (set! log (cons x log)))"
        " (list (call/cc (lambda (k) (dynamic-wind (lambda () (note 'before))"
        " (lambda () (k 'escaped)) (lambda () (note 'after))))) (reverse log)))",
        "(escaped (before after))",
    ),
    # nested: the inner after thunk runs before the outer one
    (
        "(let ((log '())) (define (note x) (set! log (cons x log)))"
        " (call/cc (lambda (k)"
        "  (dynamic-wind (lambda () (note 'b1))"
        "   (lambda () (dynamic-wind (lambda () (note 'b2)) (lambda () (k 'x)) (lambda () (note 'a2))))"
        "   (lambda () (note 'a1)))))"
        " (reverse log))",
        "(b1 b2 a2 a1)",
    ),
    # escaping to a continuation captured between the two winds leaves only the inner one
    # (R7RS 6.10; guile 3.0.8 also runs a1 and b1 again, exiting and re-entering the outer)
    (
        "(let ((log '())) (define (note x) (set! log (cons x log)))"
        " (dynamic-wind (lambda () (note 'b1))"
        "  (lambda () (call/cc (lambda (k)"
        "   (dynamic-wind (lambda () (note 'b2)) (lambda () (k 'x)) (lambda () (note 'a2)))))"
        "   (note 'middle))"
        "  (lambda () (note 'a1)))"
        " (reverse log))",
        "(b1 b2 a2 middle a1)",
    ),
    # a raise caught by guard outside runs the after thunk before the guard clause
    (
        "(let ((log '())) (define (note x) (set! log (cons x log)))"
        " (guard (e (#t (note (list 'handled e))))"
        "  (dynamic-wind (lambda () (note 'in)) (lambda () (raise 'oops)) (lambda () (note 'out))))"
        " (reverse log))",
        "(in out (handled oops))",
    ),
    # an error signaled by a primitive also unwinds
    (
        "(let ((log '())) (define (note x) (set! log (cons x log)))"
        " (guard (e (#t (note 'handled)))"
        "  (dynamic-wind (lambda () (note 'in)) (lambda () (car 1)) (lambda () (note 'out))))"
        " (reverse log))",
        "(in out handled)",
    ),
    # escaping from a loop of dynamic-winds runs each after thunk once
    (
        "(let ((n 0)) (do ((i 0 (+ i 1))) ((= i 5))"
        " (call/cc (lambda (k) (dynamic-wind (lambda () #f) (lambda () (k i)) (lambda () (set! n (+ n 1)))))))"
        " n)",
        "5",
    ),
]


@pytest.mark.parametrize("src, expected", PROCEDURES)
def test_procedure_predicate(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", APPLY)
def test_apply(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", MAP)
def test_map_family(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", FOR_EACH)
def test_for_each_family(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", CALL_CC)
def test_call_cc_escapes(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", VALUES)
def test_values(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", DYNAMIC_WIND)
def test_dynamic_wind(run, src, expected):
    assert run(src) == expected


def test_an_error_reaching_the_host_runs_the_after_thunks(interp):
    # SPEC §2: dynamic-wind runs its after-thunks when control escapes, and an error that
    # aborts the evaluation is such an escape
    from grl.errors import SchemeError

    interp.eval_string("(define log '())", source="<test>")
    with pytest.raises(SchemeError):
        interp.eval_string(
            "(dynamic-wind (lambda () (set! log (cons 'in log)))"
            " (lambda () (car 1)) (lambda () (set! log (cons 'out log))))",
            source="<test>",
        )
    from grl.reader import write_string

    assert write_string(interp.eval_string("log", source="<test>")) == "(out in)"


def test_apply_of_a_non_list_is_an_error(err):
    err("(apply + 1 2)")


def test_apply_needs_a_list(err):
    # R7RS: (apply proc arg1 ... args); the list is not optional
    assert (
        "apply: wrong number of arguments: expected at least 2, got 1"
        in err("(apply +)").sentence()
    )
    assert "expected at least 2, got 0" in err("(apply)").sentence()


def test_reentering_a_continuation_says_only_escapes_are_supported(interp):
    # re-entering a dynamic-wind after its call/cc returned: a documented limit
    # (docs/scheme.md), reported as such, and the interpreter stays usable
    from grl.errors import SchemeError

    interp.eval_string("(define k #f) (define log '())", source="<test>")
    interp.eval_string(
        "(dynamic-wind (lambda () (set! log (cons 'in log)))"
        " (lambda () (call/cc (lambda (c) (set! k c))))"
        " (lambda () (set! log (cons 'out log))))",
        source="<test>",
    )
    with pytest.raises(SchemeError) as info:
        interp.eval_string("(k 1)", source="<test>")
    assert info.value.sentence() == (
        "continuation invoked after its call/cc returned "
        "(this Scheme supports escaping continuations only)"
    )
    assert interp.eval_string("(length log)", source="<test>") == 2
