"""R7RS-small §4.3: macros (let-syntax, letrec-syntax, syntax-rules, define-syntax), with the report's own examples."""

from __future__ import annotations

import pytest

# §4.3.1 binding constructs for syntactic keywords
BINDING_CONSTRUCTS = [
    (
        (
            "(let-syntax ((given-that (syntax-rules ()"
            " ((_ test stmt1 stmt2 ...) (if test (begin stmt1 stmt2 ...))))))"
            " (let ((if #t)) (given-that if (set! if 'now)) if))"
        ),
        "now",
    ),
    (
        ("(let ((x 'outer)) (let-syntax ((m (syntax-rules () ((m) x)))) (let ((x 'inner)) (m))))"),
        "outer",
    ),
    (
        (
            "(letrec-syntax ((my-or (syntax-rules ()"
            " ((my-or) #f) ((my-or e) e)"
            " ((my-or e1 e2 ...) (let ((temp e1)) (if temp temp (my-or e2 ...)))))))"
            " (let ((x #f) (y 7) (temp 8) (let odd?) (if even?))"
            " (my-or x (let temp) (if y) y)))"
        ),
        "7",
    ),
    # let-syntax keywords are not visible in their own definitions; letrec-syntax's are
    (
        (
            "(define-syntax m (syntax-rules () ((_) 'outer)))"
            "(let-syntax ((m (syntax-rules () ((_) 'inner))) (n (syntax-rules () ((_) (m)))))"
            " (n))"
        ),
        "outer",
    ),
    (
        (
            "(define-syntax m (syntax-rules () ((_) 'outer)))"
            "(letrec-syntax ((m (syntax-rules () ((_) 'inner))) (n (syntax-rules () ((_) (m)))))"
            " (n))"
        ),
        "inner",
    ),
    ("(let-syntax () 5)", "5"),
    # the keywords are local to the body
    (
        ("(define (m) 'procedure)(list (let-syntax ((m (syntax-rules () ((_) 'macro)))) (m)) (m))"),
        "(macro procedure)",
    ),
]

# §4.3.2 pattern language
PATTERN_LANGUAGE = [
    (
        (
            "(define-syntax be-like-begin (syntax-rules ()"
            " ((be-like-begin name) (define-syntax name (syntax-rules ()"
            " ((name expr (... ...)) (begin expr (... ...))))))))"
            "(be-like-begin sequence)"
            "(sequence 1 2 3 4)"
        ),
        "4",
    ),
    ("(let ((=> #f)) (cond (#t => 'ok)))", "ok"),
    (
        (
            "(define-syntax simple-let (syntax-rules ()"
            " ((_ (head ... ((x . y) val) . tail) body1 body2 ...)"
            '  (syntax-error "expected an identifier but got" (x . y)))'
            " ((_ ((name val) ...) body1 body2 ...)"
            "  ((lambda (name ...) body1 body2 ...) val ...))))"
            "(simple-let ((a 1) (b 2)) (+ a b))"
        ),
        "3",
    ),
    # _ matches anything and binds nothing, and may appear several times
    ("(define-syntax second (syntax-rules () ((_ _ b . _) b))) (second 1 2 3 4)", "2"),
    # P ... followed by more patterns matches from both ends
    ("(define-syntax last2 (syntax-rules () ((_ x ... y z) '(y z)))) (last2 1 2 3 4)", "(3 4)"),
    ("(define-syntax firsts (syntax-rules () ((_ x ... y z) '(x ...)))) (firsts 1 2 3 4)", "(1 2)"),
    ("(define-syntax firsts (syntax-rules () ((_ x ... y z) '(x ...)))) (firsts 3 4)", "()"),
    # a datum in a pattern matches an equal? datum
    (
        (
            "(define-syntax m (syntax-rules () ((_ 1) 'one) ((_ \"s\") 'string) ((_ x) 'other)))"
            '(list (m 1) (m "s") (m 2))'
        ),
        "(one string other)",
    ),
    (
        "(define-syntax m (syntax-rules () ((_ #t) 'true) ((_ x) 'other))) (list (m #t) (m #f))",
        "(true other)",
    ),
    ("(define-syntax m (syntax-rules () ((_ a . b) '(a b)))) (m 1 2 3)", "(1 (2 3))"),
    ("(define-syntax m (syntax-rules () ((_ a . b) '(a b)))) (m 1)", "(1 ())"),
    (
        "(define-syntax m (syntax-rules () ((_ (a b) ...) '((b a) ...)))) (m (1 2) (3 4))",
        "((2 1) (4 3))",
    ),
    # templates may hold vectors and improper lists
    ("(define-syntax vt (syntax-rules () ((_ a ...) #(a ...)))) (vt 1 2 3)", "#(1 2 3)"),
    ("(define-syntax m (syntax-rules () ((_ a b) '(a . b)))) (m 1 2)", "(1 . 2)"),
    # the rules are tried in order
    (
        (
            "(define-syntax m (syntax-rules () ((_ x) 'one) ((_ x y) 'two) ((_ x ...) 'many)))"
            "(list (m 1) (m 1 2) (m 1 2 3) (m))"
        ),
        "(one two many many)",
    ),
    # a literal matches only that identifier
    (
        (
            "(define-syntax arrow (syntax-rules (->) ((_ a -> b) (cons a b)) ((_ a b c) 'no-arrow)))"
            "(list (arrow 1 -> 2) (arrow 1 + 2))"
        ),
        "((1 . 2) no-arrow)",
    ),
]

# §4.3.3 signaling errors in macro transformers: syntax-error in an unused rule is harmless
SYNTAX_ERROR = [
    (
        (
            "(define-syntax only-one (syntax-rules ()"
            ' ((_ x) x) ((_ x y ...) (syntax-error "only-one takes one argument" x))))'
            "(only-one 5)"
        ),
        "5",
    ),
]

DEFINE_SYNTAX = [
    (
        (
            "(define-syntax my-and (syntax-rules () ((_) #t) ((_ e) e) ((_ e1 e2 ...) (if e1 (my-and e2 ...) #f))))"
            "(list (my-and) (my-and 1 2 3) (my-and 1 #f 3))"
        ),
        "(#t 3 #f)",
    ),
    (
        (
            "(define-syntax while (syntax-rules () ((_ c body ...) (let lp () (when c body ... (lp))))))"
            "(define i 0) (while (< i 5) (set! i (+ i 1))) i"
        ),
        "5",
    ),
    (
        (
            "(define-syntax my-cond (syntax-rules (else)"
            " ((_ (else e ...)) (begin e ...))"
            " ((_ (c e ...) clause ...) (if c (begin e ...) (my-cond clause ...)))))"
            "(list (my-cond (#f 1) (else 2)) (my-cond (#t 'a) (else 'b)))"
        ),
        "(2 a)",
    ),
    (
        (
            "(define-syntax def-getter (syntax-rules () ((_ name val) (define (name) val))))"
            "(def-getter get-five 5) (get-five)"
        ),
        "5",
    ),
    # a macro may be used in an internal-definition context
    (
        (
            "(define-syntax def-getter (syntax-rules () ((_ name val) (define (name) val))))"
            "(define (f) (def-getter g 7) (g)) (f)"
        ),
        "7",
    ),
    # a macro's free identifiers may name globals defined after the macro
    (
        (
            "(define-syntax call-helper (syntax-rules () ((_ x) (helper x))))"
            "(define (helper x) (* x 10)) (call-helper 4)"
        ),
        "40",
    ),
    # internal define-syntax
    ("(let () (define-syntax m (syntax-rules () ((_) 1))) (+ (m) 1))", "2"),
    (
        "(define (f x) (define-syntax twice (syntax-rules () ((_ e) (* 2 e)))) (twice x)) (f 21)",
        "42",
    ),
    # a local variable shadows a global macro
    (
        "(define-syntax foo (syntax-rules () ((_) 'macro))) (let ((foo (lambda () 'proc))) (foo))",
        "proc",
    ),
    # a macro's arguments are not evaluated unless the expansion evaluates them
    ("(define-syntax ignore (syntax-rules () ((_ e) 'ignored))) (ignore (car '()))", "ignored"),
    ("(define-syntax my-quote (syntax-rules () ((_ e) 'e))) (my-quote (a b c))", "(a b c)"),
    # redefinition of a macro takes effect for later uses
    (
        (
            "(define-syntax m (syntax-rules () ((_) 1))) (define a (m))"
            "(define-syntax m (syntax-rules () ((_) 2))) (list a (m))"
        ),
        "(1 2)",
    ),
]


@pytest.mark.parametrize("src, expected", BINDING_CONSTRUCTS)
def test_let_syntax_and_letrec_syntax(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", PATTERN_LANGUAGE)
def test_pattern_language(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", SYNTAX_ERROR)
def test_syntax_error_in_an_unused_rule(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", DEFINE_SYNTAX)
def test_define_syntax(run, src, expected):
    assert run(src) == expected


def test_syntax_error_in_the_chosen_rule_reports_its_message(syntax_err):
    e = syntax_err(
        "(define-syntax only-one (syntax-rules ()"
        ' ((_ x) x) ((_ x y ...) (syntax-error "only-one takes one argument" x))))'
        "(only-one 5 6)"
    )
    assert "only-one takes one argument" in e.message


def test_vector_template_elements_are_instantiated_one_by_one(run):
    # (... template) escapes ellipses in a list template; a vector's first element being
    # ... made its elements a Python TypeError ('int' object is not iterable) before
    assert run("(define-syntax v (syntax-rules () ((_ x) '#(... x)))) (v 1)") == "#(... 1)"
    assert run("(define-syntax w (syntax-rules () ((_ x ...) '#(x ... 0)))) (w 1 2)") == (
        "#(1 2 0)"
    )


def test_vector_template_of_ellipses_alone_is_a_syntax_error(syntax_err):
    e = syntax_err("(define-syntax v (syntax-rules () ((_ x) '#(... ...)))) (v 1)")
    assert "v: no pattern variable under the ellipsis" in e.message
