"""R7RS-small §4.2: derived expression types (cond, case, let family, do, promises, parameters, quasiquote, case-lambda)."""

from __future__ import annotations

import pytest

COND = [
    ("(cond ((> 3 2) 'greater) ((< 3 2) 'less))", "greater"),
    ("(cond ((> 3 3) 'greater) ((< 3 3) 'less) (else 'equal))", "equal"),
    ("(cond ((assv 'b '((a 1) (b 2))) => cadr) (else #f))", "2"),
    ("(cond ((memv 3 '(1 2 3 4)) => length))", "2"),
    # a clause with a test only yields the test's value
    ("(cond ((+ 1 1)))", "2"),
    ("(cond (#f 1) ((memq 'c '(a b c))))", "(c)"),
    ("(cond (#f 1) (else 2 3))", "3"),
    # clause bodies are sequences
    ("(define x 0) (cond (#t (set! x 5) (+ x 1)))", "6"),
    # only the first true clause runs
    ("(define x 0) (cond (#t 'first) (#t (set! x 1) 'second)) x", "0"),
    ("(cond ('() 'empty-list-is-true) (else 'no))", "empty-list-is-true"),
]

CASE = [
    ("(case (* 2 3) ((2 3 5 7) 'prime) ((1 4 6 8 9) 'composite))", "composite"),
    (
        "(case (car '(c d)) ((a e i o u) 'vowel) ((w y) 'semivowel) (else => (lambda (x) x)))",
        "c",
    ),
    ("(case (car '(c d)) ((a e i o u) 'vowel) ((w y) 'semivowel) (else 'consonant))", "consonant"),
    ("(case 5 ((5) => (lambda (x) (* x 2))) (else 'no))", "10"),
    ("(case 'x ((x) 'ex) (else 'other))", "ex"),
    ("(case #\\a ((#\\b) 2) ((#\\a) 1) (else 0))", "1"),
    # case compares with eqv?: exact 2 is not 2.0
    ("(case 2.0 ((2) 'exact) (else 'no))", "no"),
    ("(case 2 ((2.0) 'inexact) ((2) 'exact))", "exact"),
    ("(case '() ((()) 'empty) (else 'no))", "empty"),
    ("(case 100000000000000000000 ((100000000000000000000) 'big) (else 'no))", "big"),
    ("(case #t ((#f) 'false) ((#t) 'true))", "true"),
    ("(case 3 ((1 2) 'low) ((3 4) 'mid 'middle) (else 'high))", "middle"),
]

AND_OR = [
    ("(and (= 2 2) (> 2 1))", "#t"),
    ("(and (= 2 2) (< 2 1))", "#f"),
    ("(and 1 2 'c '(f g))", "(f g)"),
    ("(and)", "#t"),
    ("(and 5)", "5"),
    ("(define x 0) (and #f (set! x 1)) x", "0"),
    ("(or (= 2 2) (> 2 1))", "#t"),
    ("(or (= 2 2) (< 2 1))", "#t"),
    ("(or #f #f #f)", "#f"),
    ("(or (memq 'b '(a b c)) (/ 3 0))", "(b c)"),
    ("(or)", "#f"),
    ("(or #f 7)", "7"),
    ("(define x 0) (or 1 (set! x 1)) x", "0"),
]

WHEN_UNLESS = [
    ("(when (= 1 1.0) 'a 'b)", "b"),
    ("(define x 0) (when (= 1 2) (set! x 1)) x", "0"),
    ("(define x 0) (when #t (set! x 1) (set! x (+ x 1))) x", "2"),
    ("(unless (= 1 2) 'a 'b)", "b"),
    ("(define x 0) (unless (= 1 1.0) (set! x 1)) x", "0"),
    ("(unless #f 'ok)", "ok"),
]

COND_EXPAND = [
    ("(cond-expand (r7rs 'yes) (else 'no))", "yes"),
    ("(cond-expand (no-such-feature-xyzzy 'yes) (else 'no))", "no"),
    ("(cond-expand ((and r7rs (not no-such-feature-xyzzy)) 1) (else 2))", "1"),
    ("(cond-expand ((or no-such-feature-xyzzy r7rs) 1) (else 2))", "1"),
    ("(cond-expand ((not r7rs) 1) (else 2))", "2"),
    ("(cond-expand ((and) 'empty-and-is-true))", "empty-and-is-true"),
    ("(cond-expand (no-such-feature-xyzzy 1) (r7rs 2) (else 3))", "2"),
    # at top level its clause may hold definitions
    ("(cond-expand (r7rs (define z 1)) (else (define z 2))) z", "1"),
    ("(cond-expand (r7rs 'a 'b))", "b"),
]

LET = [
    ("(let ((x 2) (y 3)) (* x y))", "6"),
    ("(let ((x 2) (y 3)) (let ((x 7) (z (+ x y))) (* z x)))", "35"),
    ("(let ((x 2) (y 3)) (let* ((x 7) (z (+ x y))) (* z x)))", "70"),
    ("(let () 5)", "5"),
    ("(let* () 5)", "5"),
    ("(let* ((x 1) (x (+ x 1))) x)", "2"),
    ("(let ((x 1)) (define y 2) (+ x y))", "3"),
    ("(let* ((x 1) (y (* x 10))) (define z (+ x y)) z)", "11"),
    # let initializers are evaluated outside the new bindings
    ("(define x 10) (let ((x 1) (y x)) y)", "10"),
]

LETREC = [
    (
        (
            "(letrec ((even? (lambda (n) (if (zero? n) #t (odd? (- n 1)))))"
            " (odd? (lambda (n) (if (zero? n) #f (even? (- n 1))))))"
            " (even? 88))"
        ),
        "#t",
    ),
    (
        (
            "(letrec* ((p (lambda (x) (+ 1 (q (- x 1)))))"
            " (q (lambda (y) (if (zero? y) 0 (+ 1 (p (- y 1))))))"
            " (x (p 5)) (y x))"
            " y)"
        ),
        "5",
    ),
    ("(letrec* ((a 1) (b (+ a 1))) (list a b))", "(1 2)"),
    ("(letrec ((f (lambda () g)) (g 2)) (f))", "2"),
]

LET_VALUES = [
    ("(let-values (((root rem) (exact-integer-sqrt 32))) (* root rem))", "35"),
    (
        (
            "(let ((a 'a) (b 'b) (x 'x) (y 'y))"
            " (let*-values (((a b) (values x y)) ((x y) (values a b))) (list a b x y)))"
        ),
        "(x y x y)",
    ),
    ("(let-values (((a . rest) (values 1 2 3))) (list a rest))", "(1 (2 3))"),
    ("(let-values ((all (values 1 2))) all)", "(1 2)"),
    ("(let-values (((a b) (values 1 2)) ((c) (values 3))) (list a b c))", "(1 2 3)"),
    # let-values initializers see the outer bindings, let*-values the earlier ones
    ("(let ((a 1)) (let-values (((a) (values 2)) ((b) (values a))) b))", "1"),
    ("(let ((a 1)) (let*-values (((a) (values 2)) ((b) (values a))) b))", "2"),
    ("(let-values () 'nothing)", "nothing"),
    ("(let-values (((a) 5)) a)", "5"),
]

NAMED_LET = [
    (
        (
            "(let loop ((numbers '(3 -2 1 6 -5)) (nonneg '()) (neg '()))"
            " (cond ((null? numbers) (list nonneg neg))"
            " ((>= (car numbers) 0) (loop (cdr numbers) (cons (car numbers) nonneg) neg))"
            " ((< (car numbers) 0) (loop (cdr numbers) nonneg (cons (car numbers) neg)))))"
        ),
        "((6 1 3) (-5 -2))",
    ),
    ("(let loop ((i 0) (acc '())) (if (= i 3) acc (loop (+ i 1) (cons i acc))))", "(2 1 0)"),
    ("(let fact ((n 10)) (if (= n 0) 1 (* n (fact (- n 1)))))", "3628800"),
    # the loop name is bound only inside the body
    ("(define loop 'outer) (let loop ((i 0)) (if (< i 2) (loop (+ i 1)) i)) loop", "outer"),
]

BEGIN = [
    ("(define x 0) (and (= x 0) (begin (set! x 5) (+ x 1)))", "6"),
    ("(begin 1 2 3)", "3"),
    ("(begin (define a 1) (define b 2)) (+ a b)", "3"),
    ("(let () (begin (define a 1) (define b 2)) (+ a b))", "3"),
    ("(begin (begin 'nested))", "nested"),
]

DO = [
    (
        "(do ((vec (make-vector 5)) (i 0 (+ i 1))) ((= i 5) vec) (vector-set! vec i i))",
        "#(0 1 2 3 4)",
    ),
    ("(let ((x '(1 3 5 7 9))) (do ((x x (cdr x)) (sum 0 (+ sum (car x)))) ((null? x) sum)))", "25"),
    ("(do ((i 0 (+ i 1)) (acc '())) ((= i 3) acc) (set! acc (cons i acc)))", "(2 1 0)"),
    ("(do ((i 0 (+ i 1))) ((= i 3) 'a 'b))", "b"),
    # the steps are computed with the old values, then all are rebound at once
    ("(do ((i 0 (+ i 1)) (j 10 i)) ((= i 3) (list i j)))", "(3 2)"),
    ("(do ((i 5)) (#t i))", "5"),
    # each iteration has fresh bindings, so closures see the value of their iteration
    (
        (
            "(define procs '()) (do ((i 0 (+ i 1))) ((= i 3))"
            " (set! procs (cons (lambda () i) procs))) (map (lambda (p) (p)) procs)"
        ),
        "(2 1 0)",
    ),
]

PROMISES = [
    ("(force (delay (+ 1 2)))", "3"),
    ("(let ((p (delay (+ 1 2)))) (list (force p) (force p)))", "(3 3)"),
    (
        (
            "(define integers (letrec ((next (lambda (n) (delay (cons n (next (+ n 1))))))) (next 0)))"
            "(define head (lambda (stream) (car (force stream))))"
            "(define tail (lambda (stream) (cdr (force stream))))"
            "(head (tail (tail integers)))"
        ),
        "2",
    ),
    (
        (
            "(define integers (letrec ((next (lambda (n) (delay (cons n (next (+ n 1))))))) (next 0)))"
            "(define head (lambda (stream) (car (force stream))))"
            "(define tail (lambda (stream) (cdr (force stream))))"
            "(define (stream-filter p? s)"
            "  (delay-force (if (null? (force s)) (delay '())"
            "    (let ((h (car (force s))) (t (cdr (force s))))"
            "      (if (p? h) (delay (cons h (stream-filter p? t))) (stream-filter p? t))))))"
            "(head (tail (tail (stream-filter odd? integers))))"
        ),
        "5",
    ),
    # R7RS: the promise is forced once even if forcing it re-enters it
    (
        (
            "(define count 0)"
            "(define p (delay (begin (set! count (+ count 1)) (if (> count x) count (force p)))))"
            "(define x 5)"
            "(list (force p) (begin (set! x 10) (force p)))"
        ),
        "(6 6)",
    ),
    ("(define n 0) (define p (delay (begin (set! n (+ n 1)) n))) (force p) (force p) n", "1"),
    ("(define n 0) (define p (delay (begin (set! n (+ n 1)) n))) n", "0"),
    ("(promise? (delay 1))", "#t"),
    ("(promise? (delay-force (delay 1)))", "#t"),
    ("(promise? (make-promise 1))", "#t"),
    ("(promise? 1)", "#f"),
    ("(promise? (lambda () 1))", "#f"),
    ("(force (make-promise 5))", "5"),
    ("(force (make-promise '(a b)))", "(a b)"),
    # R7RS 4.2.5: "if obj is already a promise, it is returned" (guile 3.0.8 wraps it again)
    ("(let ((p (delay 3))) (eq? p (make-promise p)))", "#t"),
    ("(force (delay-force (delay 'inner)))", "inner"),
    # delay-force runs an iterative lazy loop in constant space
    (
        (
            "(define (loop n) (delay-force (if (= n 0) (delay 'done) (loop (- n 1)))))"
            "(force (loop 100000))"
        ),
        "done",
    ),
]

PARAMETERS = [
    ("(define p (make-parameter 1)) (p)", "1"),
    ("(define p (make-parameter 1)) (parameterize ((p 2)) (p))", "2"),
    ("(define p (make-parameter 1)) (parameterize ((p 2)) 'x) (p)", "1"),
    ("(define p (make-parameter 1)) (parameterize ((p 2)) (parameterize ((p 3)) (p)))", "3"),
    (
        (
            "(define p (make-parameter 1)) (define (get) (p))"
            "(list (get) (parameterize ((p 2)) (get)) (get))"
        ),
        "(1 2 1)",
    ),
    ("(define p (make-parameter 10 (lambda (x) (* x 2)))) (p)", "20"),
    ("(define p (make-parameter 10 (lambda (x) (* x 2)))) (parameterize ((p 3)) (p))", "6"),
    (
        (
            "(define radix (make-parameter 10 (lambda (x)"
            '  (if (and (exact-integer? x) (<= 2 x 16)) x (error "invalid radix")))))'
            "(define (f n) (number->string n (radix)))"
            "(list (f 12) (parameterize ((radix 2)) (f 12)) (f 12))"
        ),
        '("12" "1100" "12")',
    ),
    (
        (
            "(define radix (make-parameter 10 (lambda (x)"
            '  (if (and (exact-integer? x) (<= 2 x 16)) x (error "invalid radix")))))'
            "(guard (e ((error-object? e) (error-object-message e))) (parameterize ((radix 0)) 'no))"
        ),
        '"invalid radix"',
    ),
    # the value is restored when control escapes from the body
    (
        (
            "(define p (make-parameter 1))"
            "(call-with-current-continuation (lambda (k) (parameterize ((p 2)) (k 0))))"
            "(p)"
        ),
        "1",
    ),
    (
        (
            "(define p (make-parameter 1))"
            "(guard (e (#t 'caught)) (parameterize ((p 2)) (raise 'oops)))"
            "(p)"
        ),
        "1",
    ),
    # all the parameter values are computed before any is bound
    (
        (
            "(define a (make-parameter 1)) (define b (make-parameter 2))"
            "(parameterize ((a 10) (b (a))) (list (a) (b)))"
        ),
        "(10 1)",
    ),
    ("(define p (make-parameter 'x)) (parameterize ((p 'y)) 'a 'b)", "b"),
]

GUARD = [
    (
        (
            "(guard (condition ((assq 'a condition) => cdr) ((assq 'b condition)))"
            " (raise (list (cons 'a 42))))"
        ),
        "42",
    ),
    (
        (
            "(guard (condition ((assq 'a condition) => cdr) ((assq 'b condition)))"
            " (raise (list (cons 'b 23))))"
        ),
        "(b . 23)",
    ),
    ("(guard (e (#t 'caught)) 'no-error)", "no-error"),
    ("(guard (e ((symbol? e) (list 'symbol e))) (raise 'boom))", "(symbol boom)"),
]

QUASIQUOTE = [
    ("`(list ,(+ 1 2) 4)", "(list 3 4)"),
    ("(let ((name 'a)) (equal? `(list ,name ',name) '(list a (quote a))))", "#t"),
    ("`(a ,(+ 1 2) ,@(map abs '(4 -5 6)) b)", "(a 3 4 5 6 b)"),
    ("`((foo ,(- 10 3)) ,@(cdr '(c)) . ,(car '(cons)))", "((foo 7) . cons)"),
    ("`#(10 5 ,(sqrt 4) ,@(map sqrt '(16 9)) 8)", "#(10 5 2 4 3 8)"),
    ("(let ((foo '(foo bar)) (@baz 'baz)) `(list ,@foo , @baz))", "(list foo bar baz)"),
    # nesting levels: only the innermost level-0 unquotes are evaluated
    (
        (
            "(equal? `(a `(b ,(+ 1 2) ,(foo ,(+ 1 3) d) e) f)"
            " '(a (quasiquote (b (unquote (+ 1 2)) (unquote (foo 4 d)) e)) f))"
        ),
        "#t",
    ),
    (
        (
            "(let ((name1 'x) (name2 'y)) (equal? `(a `(b ,,name1 ,',name2 d) e)"
            " '(a (quasiquote (b (unquote x) (unquote (quote y)) d)) e)))"
        ),
        "#t",
    ),
    ("(quasiquote (list (unquote (+ 1 2)) 4))", "(list 3 4)"),
    ("(equal? '(quasiquote (list (unquote (+ 1 2)) 4)) '`(list ,(+ 1 2) 4))", "#t"),
    ("(quasiquote (1 (unquote (+ 1 1))))", "(1 2)"),
    ("`(1 ,@'() 2)", "(1 2)"),
    ("`(1 . ,(+ 1 1))", "(1 . 2)"),
    ("`,(+ 2 3)", "5"),
    ("`()", "()"),
    ("`#()", "#()"),
    ("`(,@'(1 2) . 3)", "(1 2 . 3)"),
    # a vector's elements are templates one by one: the symbols unquote and x in a vector
    # are two elements, not an (unquote x) (a Python TypeError, or both dropped, before)
    ("(let ((x 5)) `#(unquote x))", "#(unquote x)"),
    ("(let ((x 5)) `#(1 ,x ,@(list 2 3) unquote x))", "#(1 5 2 3 unquote x)"),
    ("`#(,@'())", "#()"),
    ("`#(1 ,@(list 2 3))", "#(1 2 3)"),
    ("(let ((x 5)) `(a . ,x))", "(a . 5)"),
    ("`(1 ,@(list 2 3) ,@(list 4))", "(1 2 3 4)"),
    ("`(nested (list ,(* 2 3)))", "(nested (list 6))"),
    ("`sym", "sym"),
    ("(let ((v '(2 3))) `(1 ,v))", "(1 (2 3))"),
    # the spliced list is copied unless it is last
    ("(define l (list 1 2)) (define r `(,@l 3)) (set-car! r 99) l", "(1 2)"),
]

CASE_LAMBDA = [
    (
        (
            "(define range (case-lambda ((e) (range 0 e))"
            " ((b e) (do ((r '() (cons e r)) (e (- e 1) (- e 1))) ((< e b) r)))))"
            "(list (range 3) (range 3 5))"
        ),
        "((0 1 2) (3 4))",
    ),
    (
        (
            "(define plus (case-lambda (() 0) ((x) x) ((x y) (+ x y)) ((x y z) (+ (+ x y) z))"
            " (args (apply + args))))"
            "(list (plus) (plus 1) (plus 1 2 3) (plus 1 2 3 4 5))"
        ),
        "(0 1 6 15)",
    ),
    ("((case-lambda ((a) 'one) ((a . rest) 'many)) 1 2)", "many"),
    ("((case-lambda ((a) 'one) ((a . rest) 'many)) 1)", "one"),
    # the first clause that accepts the arguments wins
    ("((case-lambda ((a . rest) 'rest) ((a) 'one)) 1)", "rest"),
    ("((case-lambda ((a b) (list b a))) 1 2)", "(2 1)"),
    ("(procedure? (case-lambda ((x) x)))", "#t"),
]


@pytest.mark.parametrize("src, expected", COND)
def test_cond(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", CASE)
def test_case(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", AND_OR)
def test_and_or(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", WHEN_UNLESS)
def test_when_unless(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", COND_EXPAND)
def test_cond_expand(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", LET)
def test_let_and_let_star(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", LETREC)
def test_letrec(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", LET_VALUES)
def test_let_values(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", NAMED_LET)
def test_named_let(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", BEGIN)
def test_begin(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", DO)
def test_do(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", PROMISES)
def test_promises(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", PARAMETERS)
def test_parameters(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", GUARD)
def test_guard(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", QUASIQUOTE)
def test_quasiquote(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", CASE_LAMBDA)
def test_case_lambda(run, src, expected):
    assert run(src) == expected


def test_case_lambda_with_no_matching_clause_is_an_error(err):
    err("((case-lambda ((a) a) ((a b c) a)) 1 2)")


@pytest.mark.parametrize("requirement", ["(and . r7rs)", "(or r7rs . x)", "(library . x)"])
def test_cond_expand_requirement_that_is_not_a_proper_list_is_bad_syntax(syntax_err, requirement):
    # a Python TypeError ('Symbol' object is not iterable) before
    e = syntax_err(f"(cond-expand ({requirement} 1) (else 2))")
    assert e.message.startswith("cond-expand: bad syntax: the requirement")
    assert f"{requirement} is not a proper list" in e.message
    assert (e.span.line, e.span.col) == (1, 14)
