"""R7RS-small §4.3.2 syntax-rules features (SPEC §2) and hygiene: a macro's bindings never capture the user's."""

from __future__ import annotations

import pytest

LITERALS = [
    (
        (
            "(define-syntax kw (syntax-rules (on off) ((_ on) 1) ((_ off) 0) ((_ x) 'other)))"
            "(list (kw on) (kw off) (kw 5))"
        ),
        "(1 0 other)",
    ),
    (
        (
            "(define-syntax for (syntax-rules (in from to)"
            " ((_ x in lst body ...) (for-each (lambda (x) body ...) lst))"
            " ((_ x from a to b body ...) (do ((x a (+ x 1))) ((> x b)) body ...))))"
            "(define acc '())"
            "(for x in '(1 2 3) (set! acc (cons x acc)))"
            "(for i from 10 to 12 (set! acc (cons i acc)))"
            "acc"
        ),
        "(12 11 10 3 2 1)",
    ),
    # a literal in the pattern is not a pattern variable
    (
        "(define-syntax m (syntax-rules (x) ((_ x) 'literal-x) ((_ y) 'var))) (list (m x) (m z))",
        "(literal-x var)",
    ),
]

ELLIPSIS_DEPTH = [
    # depth 2: ((name val ...) ...)
    (
        (
            "(define-syntax tbl (syntax-rules () ((_ (k v ...) ...) '((k (v ...)) ...))))"
            "(tbl (a 1 2) (b 3) (c))"
        ),
        "((a (1 2)) (b (3)) (c ()))",
    ),
    (
        (
            "(define-syntax sum-rows (syntax-rules () ((_ (x ...) ...) (list (+ x ...) ...))))"
            "(sum-rows (1 2 3) (4 5) ())"
        ),
        "(6 9 0)",
    ),
    (
        (
            "(define-syntax my-let*-values (syntax-rules ()"
            " ((_ () body ...) (let () body ...))"
            " ((_ (((v ...) e) rest ...) body ...)"
            "  (call-with-values (lambda () e) (lambda (v ...) (my-let*-values (rest ...) body ...))))))"
            "(my-let*-values (((a b) (values 1 2)) ((c) (values (+ a b)))) (list a b c))"
        ),
        "(1 2 3)",
    ),
    (
        (
            "(define-syntax my-cond (syntax-rules (else)"
            " ((_ (else r ...)) (begin r ...))"
            " ((_ (t r ...) c ...) (if t (begin r ...) (my-cond c ...)))))"
            "(my-cond (#f 1 2) ((= 1 1) 3 4) (else 5))"
        ),
        "4",
    ),
    # depth 3
    (
        (
            "(define-syntax deep (syntax-rules () ((_ ((x ...) ...) ...) '(x ... ... ...))))"
            "(deep ((1 2) (3)) ((4)))"
        ),
        "(1 2 3 4)",
    ),
]

DOTTED_AND_VECTOR = [
    # an ellipsis followed by a dotted tail
    ("(define-syntax m (syntax-rules () ((_ a ... . r) '((a ...) r)))) (m 1 2 . 3)", "((1 2) 3)"),
    ("(define-syntax m (syntax-rules () ((_ a ... . r) '((a ...) r)))) (m 1 2)", "((1 2) ())"),
    (
        (
            "(define-syntax my-lambda (syntax-rules () ((_ (a ... . rest) body) (lambda (a ... . rest) body))))"
            "((my-lambda (x y . z) (list x y z)) 1 2 3 4)"
        ),
        "(1 2 (3 4))",
    ),
    # vector patterns
    (
        "(define-syntax vm (syntax-rules () ((_ #(a b ...)) (list a '(b ...))))) (vm #(1 2 3))",
        "(1 (2 3))",
    ),
    ("(define-syntax vm (syntax-rules () ((_ #(a ...)) (+ a ...)))) (vm #(1 2 3 4))", "10"),
    (
        "(define-syntax vm (syntax-rules () ((_ #()) 'empty) ((_ #(x ...)) 'full))) (list (vm #()) (vm #(1)))",
        "(empty full)",
    ),
    ("(define-syntax vm (syntax-rules () ((_ #(a ... z)) 'z))) (vm #(1 2 3))", "3"),
    (
        "(define-syntax vm (syntax-rules () ((_ #((k v) ...)) '#((v k) ...)))) (vm #((a 1) (b 2)))",
        "#((1 a) (2 b))",
    ),
    # a vector pattern does not match a list
    ("(define-syntax vm (syntax-rules () ((_ #(a)) 'vector) ((_ x) 'other))) (vm (1))", "other"),
]

CUSTOM_ELLIPSIS = [
    (
        "(define-syntax my-list (syntax-rules ::: () ((_ x :::) (list x :::)))) (my-list 1 2 3)",
        "(1 2 3)",
    ),
    ("(define-syntax my-list (syntax-rules ::: () ((_ x :::) (list x :::)))) (my-list)", "()"),
    # with a custom ellipsis, ... is an ordinary identifier
    ("(define-syntax m (syntax-rules ::: () ((_ x :::) '(x ::: ...)))) (m 1 2)", "(1 2 ...)"),
    ("(define-syntax m (syntax-rules ::: () ((_ ... x) 'x))) (m ... 5)", "5"),
    # a macro-defining macro can give the inner syntax-rules its own ellipsis
    (
        (
            "(define-syntax def-lister (syntax-rules ()"
            " ((_ name) (define-syntax name (syntax-rules ::: () ((_ x :::) (list 'name x :::)))))))"
            "(def-lister tagged) (tagged 1 2)"
        ),
        "(tagged 1 2)",
    ),
]

ELLIPSIS_ESCAPE = [
    ("(define-syntax m (syntax-rules () ((_ x) '(x (... ...))))) (m 1)", "(1 ...)"),
    (
        (
            "(define-syntax def-begin (syntax-rules ()"
            " ((_ name) (define-syntax name (syntax-rules () ((_ e (... ...)) (list e (... ...))))))))"
            "(def-begin lst) (lst 1 2 3)"
        ),
        "(1 2 3)",
    ),
    ("(define-syntax m (syntax-rules () ((_ x ...) '((... ...) x ...)))) (m 1 2)", "(... 1 2)"),
]

RECURSIVE = [
    (
        (
            "(define-syntax my-or (syntax-rules ()"
            " ((_) #f) ((_ e) e) ((_ e1 e2 ...) (let ((t e1)) (if t t (my-or e2 ...))))))"
            "(list (my-or) (my-or #f) (my-or #f 2 (car '())) (my-or #f #f))"
        ),
        "(#f #f 2 #f)",
    ),
    (
        (
            "(define-syntax rev (syntax-rules () ((_ () acc) 'acc) ((_ (x y ...) (a ...)) (rev (y ...) (x a ...)))))"
            "(rev (1 2 3) ())"
        ),
        "(3 2 1)",
    ),
    (
        (
            "(define-syntax count-args (syntax-rules () ((_) 0) ((_ x y ...) (+ 1 (count-args y ...)))))"
            "(count-args a b c d e)"
        ),
        "5",
    ),
    # a recursive macro expanding into definitions
    (
        (
            "(define-syntax define-all (syntax-rules ()"
            " ((_) (begin)) ((_ (n v) more ...) (begin (define n v) (define-all more ...)))))"
            "(define-all (a 1) (b 2) (c 3)) (list a b c)"
        ),
        "(1 2 3)",
    ),
]

MACRO_DEFINING_MACROS = [
    (
        (
            "(define-syntax def-const-macro (syntax-rules ()"
            " ((_ name value) (define-syntax name (syntax-rules () ((_) value))))))"
            "(def-const-macro five 5) (def-const-macro six 6) (+ (five) (six))"
        ),
        "11",
    ),
    (
        (
            "(define-syntax def-alias (syntax-rules ()"
            " ((_ new old) (define-syntax new (syntax-rules () ((_ args (... ...)) (old args (... ...))))))))"
            "(def-alias plus +) (plus 1 2 3)"
        ),
        "6",
    ),
    (
        (
            "(define-syntax make-let-macro (syntax-rules ()"
            " ((_ name) (let-syntax ((name (syntax-rules () ((_ x) (* x x))))) (name 7)))))"
            "(make-let-macro sq)"
        ),
        "49",
    ),
]

LET_SYNTAX = [
    ("(let-syntax ((inc (syntax-rules () ((_ x) (+ x 1))))) (inc 41))", "42"),
    (
        (
            "(letrec-syntax ((ev? (syntax-rules () ((_) #t) ((_ x . r) (od? . r))))"
            " (od? (syntax-rules () ((_) #f) ((_ x . r) (ev? . r)))))"
            " (list (ev? 1 2 3 4) (od? 1 2 3)))"
        ),
        "(#t #t)",
    ),
    # a let-syntax body is a body: it may start with definitions
    ("(let-syntax ((m (syntax-rules () ((_) 2)))) (define y (m)) (* y 10))", "20"),
]

HYGIENE = [
    # a macro's temporary does not capture the user's variable of the same name
    (
        (
            "(define-syntax my-or2 (syntax-rules () ((_ a b) (let ((temp a)) (if temp temp b)))))"
            "(define temp 5) (my-or2 #f temp)"
        ),
        "5",
    ),
    (
        (
            "(define-syntax my-or2 (syntax-rules () ((_ a b) (let ((temp a)) (if temp temp b)))))"
            "(let ((temp 5)) (my-or2 #f temp))"
        ),
        "5",
    ),
    (
        (
            "(define-syntax my-or (syntax-rules ()"
            " ((_) #f) ((_ e) e) ((_ e1 e2 ...) (let ((temp e1)) (if temp temp (my-or e2 ...))))))"
            "(define temp 'user) (let ((x #f)) (my-or x temp))"
        ),
        "user",
    ),
    # a user's local binding of if or list does not break a macro that uses them
    (
        (
            "(define-syntax my-unless (syntax-rules () ((_ c e) (if c #f e))))"
            "(let ((if (lambda (a b c) 'user-if))) (my-unless #f 'ok))"
        ),
        "ok",
    ),
    (
        "(define-syntax pair-up (syntax-rules () ((_ a b) (list a b)))) (let ((list vector)) (pair-up 1 2))",
        "(1 2)",
    ),
    (
        (
            "(define-syntax pair-up (syntax-rules () ((_ a b) (list a b))))"
            "(define (f list) (pair-up list 2)) (f 'x)"
        ),
        "(x 2)",
    ),
    (
        (
            "(define-syntax my-let1 (syntax-rules () ((_ v e body) (let ((v e)) body))))"
            "(let ((let +)) (my-let1 x 1 (let x 2)))"
        ),
        "3",
    ),
    # the body the user passes sees the user's bindings, not the macro's
    (
        (
            "(define-syntax with-x (syntax-rules () ((_ body) (let ((x 'macro)) body))))"
            "(define x 'user) (with-x x)"
        ),
        "user",
    ),
    (
        (
            "(define-syntax repeat (syntax-rules ()"
            " ((_ n body ...) (let loop ((i 0)) (when (< i n) body ... (loop (+ i 1)))))))"
            "(define count 0) (define (loop x) (set! count (+ count x)))"
            "(repeat 3 (loop 10)) count"
        ),
        "30",
    ),
    (
        (
            "(define-syntax repeat (syntax-rules ()"
            " ((_ n body ...) (let loop ((i 0)) (when (< i n) body ... (loop (+ i 1)))))))"
            "(let ((i 100) (acc '())) (repeat 3 (set! acc (cons i acc))) acc)"
        ),
        "(100 100 100)",
    ),
    # a macro's free identifiers mean what they meant where the macro was defined
    (
        "(define x 'global) (define-syntax get-x (syntax-rules () ((_) x))) (let ((x 'local)) (get-x))",
        "global",
    ),
    (
        (
            "(define (helper) 'global-helper) (define-syntax call-h (syntax-rules () ((_) (helper))))"
            "(let ((helper (lambda () 'local))) (call-h))"
        ),
        "global-helper",
    ),
    (
        ("(define-syntax ten-more (syntax-rules () ((_ e) (+ e 10))))(let ((+ *)) (ten-more 5))"),
        "15",
    ),
    # swap!
    (
        (
            "(define-syntax swap! (syntax-rules () ((_ a b) (let ((tmp a)) (set! a b) (set! b tmp)))))"
            "(define tmp 1) (define y 2) (swap! tmp y) (list tmp y)"
        ),
        "(2 1)",
    ),
    (
        (
            "(define-syntax swap! (syntax-rules () ((_ a b) (let ((tmp a)) (set! a b) (set! b tmp)))))"
            "(let ((tmp 'a) (other 'b)) (swap! tmp other) (list tmp other))"
        ),
        "(b a)",
    ),
    (
        (
            "(define-syntax swap! (syntax-rules () ((_ a b) (let ((tmp a)) (set! a b) (set! b tmp)))))"
            "(let ((x 1) (y 2)) (swap! x y) (swap! x y) (list x y))"
        ),
        "(1 2)",
    ),
    # cond's => and else keep their meaning inside a macro even when the user rebinds them
    (
        (
            "(define-syntax lookup (syntax-rules () ((_ k al) (cond ((assv k al) => cdr) (else 'none)))))"
            "(let ((=> 'user-arrow) (else #f)) (list (lookup 1 '((1 . one))) (lookup 2 '())))"
        ),
        "(one none)",
    ),
    # a macro that defines a top-level name the user chose makes it visible to the user
    (
        "(define-syntax def (syntax-rules () ((_ n v) (define n v)))) (def user-name 9) user-name",
        "9",
    ),
]


@pytest.mark.parametrize("src, expected", LITERALS)
def test_literals(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", ELLIPSIS_DEPTH)
def test_nested_ellipsis(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", DOTTED_AND_VECTOR)
def test_dotted_and_vector_patterns(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", CUSTOM_ELLIPSIS)
def test_custom_ellipsis(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", ELLIPSIS_ESCAPE)
def test_ellipsis_escape(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", RECURSIVE)
def test_recursive_macros(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", MACRO_DEFINING_MACROS)
def test_macros_defining_macros(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", LET_SYNTAX)
def test_let_syntax(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", HYGIENE)
def test_hygiene(run, src, expected):
    assert run(src) == expected
