"""SPEC §2 errors: Scheme errors carry a message phrase, irritants, the location of the form and a backtrace.

Every source starts with a newline, so a span on line 1 is never right by accident.
"""

from __future__ import annotations

import pytest

# (source, phrase in the message, line, column of the span's start)
LOCATED = [
    # unbound variable: the span is the identifier
    ("\n(define x 1)\n  (+ x undefined-var)", "unbound variable", 3, 8),
    ("\n\n    nowhere-to-be-found", "unbound variable", 3, 5),
    ("\n(define (f)\n  (let ((a 1))\n    (+ a b-is-unbound)))\n(f)", "unbound variable", 4, 10),
    # not a procedure: the span is the call
    ("\n\n   (5 3)", "not a procedure", 3, 4),
    ('\n(define s "str")\n (s 1 2)', "not a procedure", 3, 2),
    ("\n(define (f x)\n  (x 1))\n(f 'sym)", "not a procedure", 3, 3),
    ("\n(display 1)\n((car (list 1)) 2)", "not a procedure", 3, 1),
    # wrong number of arguments: the span is the call
    ("\n(define (f a b) a)\n  (display (f 1))", "wrong number of arguments", 3, 12),
    ("\n(define (f a b) a)\n(f 1 2 3)", "wrong number of arguments", 3, 1),
    ("\n(define (g a . r) a)\n  (g)", "wrong number of arguments", 3, 3),
    ("\n\n (car '(1) '(2))", "wrong number of arguments", 3, 2),
    ("\n(define h (lambda (x) x))\n\n    (h)", "wrong number of arguments", 4, 5),
    # car of a non-pair: the span is the (car x) call
    ("\n(define x 5)\n    (car x)", "expected a pair", 3, 5),
    ("\n(define (first l) (car l))\n(first '())", "expected a pair", 2, 19),
    ("\n\n  (cdr 'symbol)", "expected a pair", 3, 3),
    # vector-ref out of range: the span is the call
    ("\n(define v (vector 1 2 3))\n (vector-ref v 10)", "out of range", 3, 2),
    ("\n(define v (vector 1 2 3))\n (vector-ref v 3)", "out of range", 3, 2),
    ("\n(define (get v i)\n     (vector-ref v i))\n(get (vector) 0)", "out of range", 3, 6),
    # a macro use with no matching rule: the span is the use
    (
        "\n(define-syntax two (syntax-rules () ((_ a b) (list a b))))\n  (two 1)",
        "no syntax-rules pattern matches",
        3,
        3,
    ),
    (
        "\n(define-syntax two (syntax-rules () ((_ a b) (list a b))))\n(define (f)\n   (two 1 2 3))\n(f)",
        "no syntax-rules pattern matches",
        4,
        4,
    ),
]

# malformed special forms: (source, form name, line, column where the form starts);
# the span is the form or the part of it that is wrong, so it must lie inside the form
BAD_SYNTAX = [
    ("\n\n  (if)", "if", 3, 3),
    ("\n\n(if 1 2 3 4)", "if", 3, 1),
    ("\n\n (let ((x)) x)", "let", 3, 2),
    ("\n\n(let ((1 2)) 3)", "let", 3, 1),
    ("\n\n  (lambda)", "lambda", 3, 3),
    ("\n\n(lambda (1) 1)", "lambda", 3, 1),
    ("\n\n (define)", "define", 3, 2),
    ("\n\n(quote)", "quote", 3, 1),
    ("\n\n(quote 1 2)", "quote", 3, 1),
    ("\n\n   (set! 1 2)", "set!", 3, 4),
    ("\n\n(let* ((x 1 2)) x)", "let*", 3, 1),
    ("\n\n(letrec ((x)) x)", "letrec", 3, 1),
    ("\n\n(cond (else 1) (#t 2))", "cond", 3, 1),
    ("\n\n(case)", "case", 3, 1),
    ("\n(define (f)\n  (if))\n", "if", 3, 3),
    ("\n(define (f x)\n  (let ((y)) y))\n", "let", 3, 3),
]


@pytest.mark.parametrize("src, phrase, line, col", LOCATED)
def test_error_message_and_location(err, src, phrase, line, col):
    e = err(src)
    assert phrase in e.message
    assert e.span is not None
    assert (e.span.source, e.span.line, e.span.col) == ("<test>", line, col)


@pytest.mark.parametrize("src, form, line, col", BAD_SYNTAX)
def test_bad_syntax_names_the_form_and_its_location(syntax_err, src, form, line, col):
    e = syntax_err(src)
    assert "bad syntax" in e.message
    assert form in e.format()
    assert e.span is not None
    assert e.span.line == line
    assert col <= e.span.col < _form_end(src.split("\n")[line - 1], col)


def _form_end(text, col):
    """The column just after the parenthesized form that starts at `col` of `text`."""
    depth = 0
    for i in range(col - 1, len(text)):
        depth += {"(": 1, ")": -1}.get(text[i], 0)
        if depth == 0:
            return i + 2
    raise AssertionError(f"no complete form at column {col} of {text!r}")


def test_unbound_variable_names_the_variable(err):
    e = err("\n(+ 1 surely-undefined-name)")
    assert "surely-undefined-name" in e.format()
    assert e.span.end_line == 2
    assert e.span.end_col - e.span.col == len("surely-undefined-name")


@pytest.mark.parametrize("args", ["1", "1 2 3 4 5"])  # the shaped call nodes and the general one
def test_an_unbound_procedure_name_suggests_the_close_one(err, args):
    e = err(f"\n(define (square-it x) (* x x))\n(sqaure-it {args})")
    assert e.message == "unbound variable: sqaure-it (did you mean square-it?)"
    assert (e.span.line, e.span.col) == (3, 1)


def test_an_unbound_procedure_name_far_from_every_name_gets_no_suggestion(err):
    e = err("\n(zzqqxx 1)")
    assert e.message == "unbound variable: zzqqxx"


def test_wrong_number_of_arguments_names_the_procedure_and_arity(err):
    e = err("\n(define (two-args a b) a)\n(two-args 1)")
    assert "wrong number of arguments" in e.message
    assert "two-args" in e.format()
    assert "expected exactly 2" in e.format()


def test_wrong_number_of_arguments_of_a_primitive(err):
    e = err("\n(car 1 2)")
    assert "wrong number of arguments" in e.message
    assert "car" in e.format()
    assert "expected exactly 1" in e.format()


def test_wrong_number_of_arguments_with_rest_args_names_the_procedure(err):
    e = err("\n(define (at-least-one a . r) a)\n(at-least-one)")
    assert "wrong number of arguments" in e.message
    assert "at-least-one" in e.format()


def test_error_call_message_irritants_and_location(err):
    from grl.reader import write_string

    e = err('\n\n (error "my message" 42 \'sym)')
    assert e.message == "my message"
    assert [write_string(x) for x in e.irritants] == ["42", "sym"]
    assert (e.span.line, e.span.col) == (3, 2)


def test_format_gives_location_sentence_line_and_caret(err):
    e = err('\n\n (error "my message" 42)')
    lines = e.format().splitlines()
    assert lines[0] == "<test>:3:2: error: my message 42"
    assert lines[1].strip() == '(error "my message" 42)'
    assert lines[2].strip().startswith("^")
    assert lines[2].index("^") == lines[1].index("(")


def test_format_of_unbound_variable_points_at_it(err):
    e = err("\n(define x 1)\n  (+ x undefined-var)")
    lines = e.format().splitlines()
    assert lines[0].startswith("<test>:3:8: error: ")
    assert "unbound variable" in lines[0]
    assert lines[2].index("^") == lines[1].index("undefined-var")


def test_error_inside_a_procedure_is_located_in_its_body(err):
    e = err('\n(define (check x)\n  (if (< x 0)\n      (error "negative" x)\n      x))\n(check -1)')
    assert e.message == "negative"
    assert (e.span.line, e.span.col) == (4, 7)


def test_backtrace_lists_the_procedures_innermost_first(err):
    e = err(
        "\n(define (inner x) (+ 1 (car x)))"
        "\n(define (middle x) (+ 1 (inner x)))"
        "\n(define (outer x) (+ 1 (middle x)))"
        "\n(+ 1 (outer 5))"
    )
    assert "expected a pair" in e.message
    names = [name for name, _span in e.backtrace]
    assert "inner" in names and "middle" in names and "outer" in names
    assert names.index("inner") < names.index("middle") < names.index("outer")
    assert "backtrace" in e.format()


def test_errors_in_a_loaded_file_name_the_file(interp, tmp_path):
    from grl.errors import SchemeError

    path = tmp_path / "bad.scm"
    path.write_text("(define (f x)\n  (* x 2))\n  (f 1 2)\n")
    with pytest.raises(SchemeError) as info:
        interp.load(str(path))
    e = info.value
    assert "wrong number of arguments" in e.message
    assert e.span.source.endswith("bad.scm")
    assert (e.span.line, e.span.col) == (3, 3)
    assert e.format().startswith(f"{e.span.source}:3:3: error: ")


def test_an_error_object_raised_through_a_guard_keeps_its_location(err):
    e = err('\n(guard (e ((string? e) e))\n   (error "not caught" 1))')
    assert e.message == "not caught"
    assert (e.span.line, e.span.col) == (3, 4)


# ---- the interpreter survives errors ----------------------------------------------------


def _expect_error(interp, src):
    from grl.errors import SchemeError

    with pytest.raises(SchemeError):
        interp.eval_string(src, source="<test>")


@pytest.mark.parametrize(
    "bad",
    [
        "(car 1)",
        "(undefined-thing)",
        "(5 5)",
        "(vector-ref (vector) 0)",
        '(error "boom")',
        "(raise 'x)",
        "((lambda (x) x))",
        "(define-syntax two (syntax-rules () ((_ a b) a))) (two 1)",
    ],
)
def test_the_same_interpreter_works_after_an_error(interp, bad):
    interp.eval_string("(define before 10)", source="<test>")
    _expect_error(interp, bad)
    assert interp.eval_string("(define y 2) (+ y before)", source="<test>") == 12


def test_forms_before_the_error_in_the_same_text_stay_defined(interp):
    _expect_error(interp, "(define b 1) (car 1) (define c 2)")
    assert interp.eval_string("b", source="<test>") == 1


def test_parameter_is_restored_after_an_error_reaches_the_host(interp):
    interp.eval_string("(define p (make-parameter 1))", source="<test>")
    _expect_error(interp, "(parameterize ((p 2)) (car 1))")
    assert interp.eval_string("(p)", source="<test>") == 1


def test_no_exception_handler_is_left_installed_after_an_error(interp):
    _expect_error(interp, "(with-exception-handler (lambda (e) 'x) (lambda () (car 1)))")
    # with no handler left over, an unhandled raise-continuable reaches the host again
    _expect_error(interp, "(raise-continuable 5)")


def test_the_interpreter_works_after_a_bad_syntax_error(interp):
    from grl.errors import GrlSyntaxError, SchemeError

    with pytest.raises((SchemeError, GrlSyntaxError)):
        interp.eval_string("\n(if)", source="<test>")
    assert interp.eval_string("(if #t 1 2)", source="<test>") == 1


def test_the_interpreter_works_after_a_reader_error(interp):
    from grl.errors import GrlSyntaxError

    with pytest.raises(GrlSyntaxError):
        interp.eval_string("\n(+ 1", source="<test>")
    assert interp.eval_string("(+ 1 2)", source="<test>") == 3


def test_a_python_exception_never_escapes(interp):
    # errors from host-level operations come back as SchemeError, never as Python errors
    for src in [
        "(vector-ref (vector 1 2) 1.5)",
        '(string-ref "abc" \'x)',
        "(list-tail '(1) 5)",
        "(exact (/ 0. 0.))",
        "(integer->char 99999999)",
        "(expt 0 -1)",
        "(string->symbol 5)",
        "(apply car '(1 2))",
        "(symbol->string 1)",
    ]:
        _expect_error(interp, src)
