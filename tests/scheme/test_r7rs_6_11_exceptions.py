"""R7RS-small §6.11: exceptions (with-exception-handler, raise, raise-continuable, error, error objects, guard)."""

from __future__ import annotations

import pytest

HANDLERS = [
    (
        "(with-exception-handler (lambda (con) 42) (lambda () (+ (raise-continuable 'oops) 23)))",
        "65",
    ),
    ("(with-exception-handler (lambda (e) 0) (lambda () (+ 1 (raise-continuable 'c))))", "1"),
    (
        "(call/cc (lambda (k) (with-exception-handler (lambda (x) (k (list 'caught x)))"
        " (lambda () (raise 'boom)))))",
        "(caught boom)",
    ),
    ("(with-exception-handler (lambda (e) 'unused) (lambda () 'normal))", "normal"),
    # the handler runs with the outer handler installed
    (
        "(with-exception-handler (lambda (e) (list 'outer e))"
        " (lambda () (with-exception-handler (lambda (e) (raise-continuable (list 'inner e)))"
        " (lambda () (raise-continuable 1)))))",
        "(outer (inner 1))",
    ),
    # a handler that returns from a non-continuable raise causes a secondary exception
    # in the dynamic environment of the handler, which the outer guard catches
    (
        "(guard (e (#t 'outer)) (with-exception-handler (lambda (x) 'ignored) (lambda () (raise 'boom))))",
        "outer",
    ),
    # the handler sees exactly the raised object
    (
        "(define obj (list 1 2)) (call/cc (lambda (k) (with-exception-handler (lambda (e) (k (eq? e obj)))"
        " (lambda () (raise obj)))))",
        "#t",
    ),
    (
        "(call/cc (lambda (k) (with-exception-handler (lambda (e) (k (error-object-message e)))"
        ' (lambda () (error "from error" 1)))))',
        '"from error"',
    ),
]

ERROR_OBJECTS = [
    (
        '(guard (e ((error-object? e) (error-object-message e))) (error "Something bad" 1 2))',
        '"Something bad"',
    ),
    (
        '(guard (e ((error-object? e) (error-object-irritants e))) (error "Something bad" 1 2))',
        "(1 2)",
    ),
    # the irritants are a list, empty when there are none (guile 3.0.8 answers #f)
    ('(guard (e (#t (error-object-irritants e))) (error "msg"))', "()"),
    ('(guard (e (#t (error-object-irritants e))) (error "msg" \'a "b" 3 \'(4)))', '(a "b" 3 (4))'),
    ("(guard (e (#t (error-object? e))) (raise 42))", "#f"),
    ("(error-object? 'x)", "#f"),
    ('(error-object? "Something bad")', "#f"),
    ('(guard (e (#t (error-object? e))) (error "x"))', "#t"),
    # an error object is a first-class value
    (
        '(define saved (guard (e (#t e)) (error "kept" 7))) (list (error-object-message saved) (error-object-irritants saved))',
        '("kept" (7))',
    ),
]

GUARD = [
    ("(guard (e ((symbol? e) (list 'sym e))) (raise 'boom))", "(sym boom)"),
    ("(guard (e ((string? e) 'str) ((symbol? e) 'sym)) (raise 'x))", "sym"),
    ("(guard (e ((number? e) (* e 2))) (raise 21))", "42"),
    ("(guard (e ((assq 'a e) => cdr) ((assq 'b e))) (raise (list (cons 'a 42))))", "42"),
    ("(guard (e ((assq 'a e) => cdr) ((assq 'b e))) (raise (list (cons 'b 23))))", "(b . 23)"),
    ("(guard (e ((memq e '(a b c)))) (raise 'b))", "(b c)"),
    ("(guard (e ((string? e) 'str) (else (list 'else e))) (raise 1))", "(else 1)"),
    ("(guard (e (else 'a 'b)) (raise 1))", "b"),
    ("(guard (e (#t 'caught)) (+ 1 2))", "3"),
    ("(guard (e (#t 'caught)) 1 2 (+ 1 2))", "3"),
    ("(guard (e (#f 'no)) 'fine)", "fine"),
    # with no matching clause the object is raised again, to the outer guard
    (
        "(guard (outer (#t (list 'outer outer))) (guard (inner ((string? inner) 'str)) (raise 'sym)))",
        "(outer sym)",
    ),
    (
        "(guard (outer ((error-object? outer) (error-object-message outer)))"
        ' (guard (inner ((string? inner) \'str)) (error "passed through")))',
        '"passed through"',
    ),
    # re-raised with raise-continuable: an outer handler's value returns to the original raise
    (
        "(with-exception-handler (lambda (e) 10)"
        " (lambda () (+ 1 (guard (e ((string? e) 'str)) (raise-continuable 'not-a-string)))))",
        "11",
    ),
    # a guard clause may itself raise, to the next guard out
    (
        "(guard (e (#t (list 'second e))) (guard (e (#t (raise (list 'first e)))) (raise 'x)))",
        "(second (first x))",
    ),
    # guard's variable is bound only in the clauses
    ("(define e 'outer-e) (guard (e (#t e)) (raise 'inner-e))", "inner-e"),
    ("(define e 'outer-e) (guard (e (#t e)) (raise 'inner-e)) e", "outer-e"),
    # guard catches errors signaled by primitives, as error objects
    ("(guard (e ((error-object? e) 'caught)) (car 1))", "caught"),
    ("(guard (e (#t 'caught)) (vector-ref (vector 1 2) 10))", "caught"),
    ("(guard (e ((error-object? e) 'err)) (surely-unbound-variable-xyz))", "err"),
    ("(guard (e ((error-object? e) 'err)) ('not-a-procedure 1))", "err"),
    ("(guard (e ((error-object? e) 'err)) ((lambda (x) x)))", "err"),
    ("(guard (e ((error-object? e) 'err)) (/ 1 0))", "err"),
    ("(guard (e ((error-object? e) (string? (error-object-message e)))) (car 1))", "#t"),
    (
        "(guard (e ((error-object? e) (list? (error-object-irritants e)))) (vector-ref (vector) 0))",
        "#t",
    ),
    # a guard in a loop leaves nothing behind
    (
        "(let loop ((i 0) (acc 0)) (if (= i 100) acc (loop (+ i 1) (+ acc (guard (e (#t e)) (raise 1))))))",
        "100",
    ),
]

CATEGORIES = [
    (
        "(guard (e ((read-error? e) 'read-error) (else 'other)) (read (open-input-string \"(1 2\")))",
        "read-error",
    ),
    (
        "(guard (e ((read-error? e) 'read-error) (else 'other)) (read (open-input-string \")\")))",
        "read-error",
    ),
    ("(guard (e ((read-error? e) 'read-error) (else 'other)) (error \"plain\"))", "other"),
    ("(read-error? 'x)", "#f"),
    # opening a missing file raises an object satisfying file-error? (R7RS 6.13.1; guile
    # 3.0.8 raises a system error that its file-error? does not recognize)
    (
        "(guard (e ((file-error? e) 'file-error) (else 'other))"
        ' (open-input-file "/nonexistent-dir-grl-tests/no-such-file.scm"))',
        "file-error",
    ),
    ("(guard (e ((file-error? e) 'file-error) (else 'other)) (error \"plain\"))", "other"),
    ("(file-error? 'x)", "#f"),
    (
        '(guard (e ((error-object? e) \'error-object)) (open-input-file "/nonexistent-dir-grl-tests/x"))',
        "error-object",
    ),
]


@pytest.mark.parametrize("src, expected", HANDLERS)
def test_with_exception_handler(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", ERROR_OBJECTS)
def test_error_objects(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", GUARD)
def test_guard(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", CATEGORIES)
def test_read_and_file_errors(run, src, expected):
    assert run(src) == expected


def test_uncaught_error_reaches_the_host_as_its_error_object(err):
    from grl.reader import write_string

    e = err('(error "bad thing" 1 "two" \'three)')
    assert e.message == "bad thing"
    assert [write_string(x) for x in e.irritants] == ["1", '"two"', "three"]
    assert e.payload is e


def test_uncaught_raise_carries_the_raised_object(err):
    from grl.reader import write_string

    e = err("(raise (list 'my-condition 42))")
    assert write_string(e.payload) == "(my-condition 42)"


def test_uncaught_raise_continuable_is_an_error(err):
    from grl.reader import write_string

    e = err("(+ 1 (raise-continuable 'nobody-handles-this))")
    assert write_string(e.payload) == "nobody-handles-this"


def test_a_handler_returning_from_raise_is_an_error_at_top_level(err):
    err("(with-exception-handler (lambda (e) 'returned) (lambda () (raise 'boom)))")


def test_a_re_raised_error_object_is_the_same_object(err):
    e = err('(guard (e ((string? e) \'no)) (error "kept identity" 5))')
    assert e.message == "kept identity"
    assert e.payload is e
