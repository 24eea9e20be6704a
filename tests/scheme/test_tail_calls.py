"""R7RS-small §3.5 proper tail recursion (SPEC §2): tail loops run in constant Python stack."""

from __future__ import annotations

import pytest

N = 100000

# every construct R7RS §3.5 lists as passing on a tail context, each looping N times
TAIL_CONTEXTS = [
    ("if", f"(define (f n) (if (= n 0) 'done (f (- n 1)))) (f {N})"),
    ("cond", f"(define (f n) (cond ((= n 0) 'done) (else (f (- n 1))))) (f {N})"),
    ("cond-clause", f"(define (f n) (cond ((= n 0) 'done) (#t 'ignored (f (- n 1))))) (f {N})"),
    ("cond =>", f"(define (f n) (cond ((= n 0) 'done) ((- n 1) => f))) (f {N})"),
    (
        "case",
        f"(define (f n) (case (if (= n 0) 'stop 'go) ((stop) 'done) (else (f (- n 1))))) (f {N})",
    ),
    (
        "case clause",
        f"(define (f n) (case (if (= n 0) 'stop 'go) ((stop) 'done) ((go) (f (- n 1))))) (f {N})",
    ),
    ("case =>", f"(define (f n) (case n ((0) 'done) (else => (lambda (m) (f (- m 1)))))) (f {N})"),
    ("and", f"(define (f n) (if (= n 0) 'done (and #t (f (- n 1))))) (f {N})"),
    ("or", f"(define (f n) (if (= n 0) 'done (or #f (f (- n 1))))) (f {N})"),
    ("when", f"(define (f n) (if (= n 0) 'done (when #t 'x (f (- n 1))))) (f {N})"),
    ("unless", f"(define (f n) (if (= n 0) 'done (unless #f 'x (f (- n 1))))) (f {N})"),
    ("let", f"(define (f n) (if (= n 0) 'done (let ((m (- n 1))) (f m)))) (f {N})"),
    ("let*", f"(define (f n) (if (= n 0) 'done (let* ((a 1) (m (- n a))) (f m)))) (f {N})"),
    (
        "letrec",
        f"(define (f n) (if (= n 0) 'done (letrec ((g (lambda () 1))) (f (- n (g)))))) (f {N})",
    ),
    ("letrec*", f"(define (f n) (if (= n 0) 'done (letrec* ((a 1) (b a)) (f (- n b))))) (f {N})"),
    (
        "let-values",
        f"(define (f n) (if (= n 0) 'done (let-values (((a b) (values 1 2))) (f (- n a))))) (f {N})",
    ),
    (
        "let*-values",
        f"(define (f n) (if (= n 0) 'done (let*-values (((a) (values 1))) (f (- n a))))) (f {N})",
    ),
    ("begin", f"(define (f n) (if (= n 0) 'done (begin 1 (f (- n 1))))) (f {N})"),
    ("body", f"(define (f n) (define m (- n 1)) 'ignored (if (< m 0) 'done (f m))) (f {N})"),
    (
        "do result",
        f"(define (f n) (do ((i 0 (+ i 1))) ((= i 1) (if (= n 0) 'done (f (- n 1)))))) (f {N})",
    ),
    ("named let", f"(let loop ((i {N})) (if (= i 0) 'done (loop (- i 1))))"),
    ("lambda", f"(define f (lambda (n) (if (= n 0) 'done (f (- n 1))))) (f {N})"),
    (
        "case-lambda",
        f"(define f (case-lambda ((n) (if (= n 0) 'done (f (- n 1)))) ((a b) 0))) (f {N})",
    ),
    ("apply", f"(define (f n) (if (= n 0) 'done (apply f (list (- n 1))))) (f {N})"),
    (
        "call-with-values",
        f"(define (f n) (if (= n 0) 'done (call-with-values (lambda () (- n 1)) f))) (f {N})",
    ),
    ("let-syntax", f"(define (f n) (if (= n 0) 'done (let-syntax () (f (- n 1))))) (f {N})"),
    (
        "macro",
        "(define-syntax my-if (syntax-rules () ((_ c a b) (cond (c a) (else b)))))"
        f"(define (f n) (my-if (= n 0) 'done (f (- n 1)))) (f {N})",
    ),
    ("call/cc", f"(define (f n) (if (= n 0) 'done (call/cc (lambda (k) (f (- n 1)))))) (f {N})"),
    (
        "mutual recursion",
        "(define (my-even? n) (if (= n 0) 'done (my-odd? (- n 1))))"
        f"(define (my-odd? n) (if (= n 0) 'done (my-even? (- n 1)))) (my-even? {N})",
    ),
    (
        "closure returned",
        f"(define (make) (lambda (n) (if (= n 0) 'done ((make) (- n 1))))) ((make) {N})",
    ),
]


def test_named_let_loop_of_a_million(run):
    assert run("(let loop ((i 0)) (if (< i 1000000) (loop (+ i 1)) i))") == "1000000"


@pytest.mark.parametrize("construct, src", TAIL_CONTEXTS, ids=[c for c, _ in TAIL_CONTEXTS])
def test_tail_call_in(run, construct, src):
    assert run(src) == "done"


def test_even_odd_mutual_recursion_100000_deep(run):
    src = (
        "(define (my-even? n) (if (= n 0) #t (my-odd? (- n 1))))"
        "(define (my-odd? n) (if (= n 0) #f (my-even? (- n 1))))"
        "(list (my-even? 100000) (my-odd? 100000) (my-even? 100001))"
    )
    assert run(src) == "(#t #f #f)"


def test_do_loop(run):
    assert run("(do ((i 0 (+ i 1)) (s 0 (+ s i))) ((= i 100000) s))") == "4999950000"


def test_accumulating_loop_builds_a_long_list(run):
    assert (
        run(
            "(let loop ((i 0) (acc '())) (if (= i 100000) (length acc) (loop (+ i 1) (cons i acc))))"
        )
        == "100000"
    )


def test_moderate_non_tail_recursion_works(run):
    src = "(define (build n) (if (= n 0) '() (cons n (build (- n 1))))) (length (build 1000))"
    assert run(src) == "1000"


def test_deep_non_tail_recursion_returns_or_says_recursion_too_deep(interp):
    from grl.errors import SchemeError

    src = "(define (len l) (if (null? l) 0 (+ 1 (len (cdr l))))) (len (make-list 100000 'x))"
    try:
        value = interp.eval_string(src, source="<test>")
    except SchemeError as e:
        assert "recursion too deep" in e.message
    else:
        assert value == 100000
    # the interpreter works afterwards, with its definitions
    assert interp.eval_string("(+ 1 2)", source="<test>") == 3
    assert interp.eval_string("(len '(a b c))", source="<test>") == 3


def test_runaway_recursion_is_a_scheme_error(interp):
    from grl.errors import SchemeError

    src = "(define (forever n) (+ 1 (forever n))) (forever 0)"
    with pytest.raises(SchemeError) as info:
        interp.eval_string(src, source="<test>")
    assert "recursion too deep" in info.value.message
    assert interp.eval_string("(* 6 7)", source="<test>") == 42


# library procedures must not recurse on the length of their arguments
LONG_LISTS = [
    ("(length (map (lambda (x) x) (make-list 100000 1)))", "100000"),
    ("(length (map + (make-list 100000 1) (make-list 100000 2)))", "100000"),
    ("(let ((n 0)) (for-each (lambda (x) (set! n (+ n x))) (make-list 100000 1)) n)", "100000"),
    ("(length (append (make-list 100000 1) '(2)))", "100001"),
    ("(length (list-copy (make-list 100000 1)))", "100000"),
    ("(length (reverse (make-list 100000 1)))", "100000"),
    ("(equal? (make-list 100000 1) (make-list 100000 1))", "#t"),
    ("(length (apply list (make-list 100000 1)))", "100000"),
    ("(apply + (make-list 100000 1))", "100000"),
    ("(vector-length (list->vector (make-list 100000 1)))", "100000"),
    ("(length (vector->list (make-vector 100000 0)))", "100000"),
    ("(string-length (list->string (make-list 100000 #\\a)))", "100000"),
    ("(car (memv 5 (append (make-list 100000 1) '(5))))", "5"),
    ("(assv 'k (append (map (lambda (i) (cons i i)) (make-list 100000 0)) '((k . v))))", "(k . v)"),
    ("(length (list-tail (make-list 100000 1) 99999))", "1"),
    ("(list? (make-list 100000 1))", "#t"),
    (
        "(let ((p (open-output-string))) (write (make-list 100000 1) p) (string-length (get-output-string p)))",
        "200001",
    ),
    ("(length `(0 ,@(make-list 100000 1)))", "100001"),
]


@pytest.mark.slow  # lists of 100,000 elements: in CI, not in the fast tier
@pytest.mark.parametrize("src, expected", LONG_LISTS)
def test_long_lists(run, src, expected):
    assert run(src) == expected


@pytest.mark.slow  # a long computation: in CI, not in the fast tier
def test_printing_a_long_list(run):
    assert len(run("(make-list 100000 1)")) == 200001


def test_printing_a_deeply_nested_list(run):
    text = run("(let loop ((i 0) (acc '())) (if (= i 10000) acc (loop (+ i 1) (list acc))))")
    assert text == "(" * 10000 + "()" + ")" * 10000


def test_escaping_continuations_in_a_long_loop(run):
    src = (
        "(let loop ((i 0)) (if (< i 100000) (begin (call/cc (lambda (k) (k i))) (loop (+ i 1))) i))"
    )
    assert run(src) == "100000"


def test_guard_in_a_long_loop(run):
    src = "(let loop ((i 0) (acc 0)) (if (= i 10000) acc (loop (+ i 1) (+ acc (guard (e (#t 1)) (raise 'x))))))"
    assert run(src) == "10000"


def test_dynamic_wind_in_a_long_loop(run):
    src = (
        "(define n 0)"
        "(let loop ((i 0)) (when (< i 10000)"
        " (dynamic-wind (lambda () #f) (lambda () i) (lambda () (set! n (+ n 1))))"
        " (loop (+ i 1))))"
        "n"
    )
    assert run(src) == "10000"


def test_a_string_port_loop(run):
    src = (
        "(define p (open-output-string))"
        "(do ((i 0 (+ i 1))) ((= i 10000)) (write-char #\\x p))"
        "(string-length (get-output-string p))"
    )
    assert run(src) == "10000"
