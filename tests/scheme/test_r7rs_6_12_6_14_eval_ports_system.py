"""R7RS-small §6.12-§6.14: eval, input and output (string ports, read, write, display), system interface."""

from __future__ import annotations

import pytest

EVAL = [
    ("(eval '(* 7 3) (interaction-environment))", "21"),
    ("(let ((f (eval '(lambda (f x) (f x x)) (interaction-environment)))) (f + 10))", "20"),
    ("(eval '(define zz 5) (interaction-environment)) zz", "5"),
    ("(define yy 6) (eval 'yy (interaction-environment))", "6"),
    ("(eval (list '+ 1 2) (interaction-environment))", "3"),
    ("(eval '(let ((x 1)) (+ x 1)) (interaction-environment))", "2"),
    ("(eval '(if #t 'yes 'no) (interaction-environment))", "yes"),
    ("(eval ''quoted (interaction-environment))", "quoted"),
    ("(eval 42 (interaction-environment))", "42"),
    (
        "(define-syntax m (syntax-rules () ((_ x) (* x 2)))) (eval '(m 21) (interaction-environment))",
        "42",
    ),
    (
        "(eval '(begin (define-syntax n (syntax-rules () ((_) 'n))) (n)) (interaction-environment))",
        "n",
    ),
    # (scheme eval)'s environment procedure for the standard libraries
    ("(eval '(* 7 3) (environment '(scheme base)))", "21"),
    ("(eval '(* 7 3) (environment '(scheme base) '(scheme inexact)))", "21"),
    # (scheme r5rs): the report's environment and the syntax-only one
    ("(eval '(+ 1 2) (scheme-report-environment 5))", "3"),
    ("(eval '(let loop ((i 0)) (if (< i 3) (loop (+ i 1)) i)) (scheme-report-environment 5))", "3"),
    ("(eval '(if #t 'yes 'no) (null-environment 5))", "yes"),
    ("(eval '(let ((x 1)) (case x ((1) 'one) (else 'other))) (null-environment 5))", "one"),
    ("(eval '`(1 ,@'(2 3)) (null-environment 5))", "(1 2 3)"),
    ("(eval '((lambda (x) x) 7) (null-environment 5))", "7"),
    # the standard environments see the standard bindings, not the program's
    ("(define (car x) 'mine) (eval '(car '(1 2)) (scheme-report-environment 5))", "1"),
    ("(define (car x) 'mine) (eval '(car '(1 2)) (environment '(scheme base)))", "1"),
    ("(define (car x) 'mine) (eval '(car '(1 2)) (interaction-environment))", "mine"),
    ("(define zz 5) (eval '(define zz 6) (scheme-report-environment 5)) zz", "5"),
    ("(eq? (scheme-report-environment 5) (scheme-report-environment 5))", "#t"),
    ("(eq? (scheme-report-environment 5) (null-environment 5))", "#f"),
]


@pytest.mark.parametrize(
    "src, message",
    [
        ("(eval '(+ 1 2) (null-environment 5))", "unbound variable: +"),
        ("(eval 'zz (scheme-report-environment 5))", "unbound variable: zz"),
        ("(null-environment 6)", "null-environment: expected the report version 5 (or 7), got 6"),
        (
            "(scheme-report-environment 'r5rs)",
            "scheme-report-environment: expected the report version 5",
        ),
        ("(scheme-report-environment)", "expected exactly 1, got 0"),
        ("(environment 'scheme)", "environment: expected an import set such as (scheme base)"),
    ],
)
def test_environment_errors(err, src, message):
    assert message in err(src).sentence()


# R7RS writes |a b| for a symbol that needs bars and #u8(...) for bytevectors
# (guile 3.0.8: #{a b}#, even for display, and #vu8(...))
STRING_PORTS = [
    ("(let ((p (open-output-string))) (write 'abc p) (get-output-string p))", '"abc"'),
    (
        '(let ((p (open-output-string))) (display "hi" p) (write "hi" p) (get-output-string p))',
        '"hi\\"hi\\""',
    ),
    (
        "(let ((p (open-output-string))) (write #\\a p) (display #\\a p) (get-output-string p))",
        '"#\\\\aa"',
    ),
    (
        '(let ((p (open-output-string))) (write \'(1 "two" #\\3 4.5) p) (get-output-string p))',
        '"(1 \\"two\\" #\\\\3 4.5)"',
    ),
    (
        '(let ((p (open-output-string))) (display \'(1 "two" #\\3) p) (get-output-string p))',
        '"(1 two 3)"',
    ),
    (
        '(let ((p (open-output-string))) (write-string "abc" p) (write-char #\\d p) (get-output-string p))',
        '"abcd"',
    ),
    ("(let ((p (open-output-string))) (get-output-string p))", '""'),
    # get-output-string gives everything written so far, and writing may go on
    (
        '(let ((p (open-output-string))) (display "a" p) (get-output-string p)'
        ' (display "b" p) (get-output-string p))',
        '"ab"',
    ),
    (
        "(let ((p (open-output-string))) (write '|a b| p) (display '|a b| p) (get-output-string p))",
        '"|a b|a b"',
    ),
    (
        "(let ((p (open-output-string))) (write 1/2 p) (display -0.5 p) (get-output-string p))",
        '"1/2-0.5"',
    ),
    # symbols that would read as numbers are written with bars, and read back
    (
        "(let ((p (open-output-string))) (write '(|+i| |-i| |+NaN.0abc| |\\\\123|) p)"
        " (get-output-string p))",
        '"(|+i| |-i| |+NaN.0abc| |\\\\\\\\123|)"',
    ),
    (
        "(let ((p (open-output-string))) (write '(|+i| |\\\\123|) p)"
        " (equal? (read (open-input-string (get-output-string p))) '(|+i| |\\\\123|)))",
        "#t",
    ),
    (
        "(let ((p (open-output-string))) (write (list 1+2i (sqrt -4) 1.5e-7 1e21) p)"
        " (get-output-string p))",
        '"(1+2i +2i 1.5e-7 1.0e21)"',
    ),
    ("(let ((p (open-output-string))) (write #(1 #t #f) p) (get-output-string p))", '"#(1 #t #f)"'),
    ("(let ((p (open-output-string))) (write '() p) (get-output-string p))", '"()"'),
    (
        '(let ((p (open-output-string))) (write-string "abcdef" p 2 4) (get-output-string p))',
        '"cd"',
    ),
    # shared but acyclic structure is not labeled by write
    (
        "(let ((p (open-output-string)) (x (list 1))) (write (list x x) p) (get-output-string p))",
        '"((1) (1))"',
    ),
    (
        '(let ((p (open-output-string))) (write-simple \'(a "b") p) (get-output-string p))',
        '"(a \\"b\\")"',
    ),
    ('(call-with-port (open-input-string "42") read)', "42"),
    (
        "(let ((p (open-output-bytevector))) (write-u8 65 p) (write-u8 66 p) (get-output-bytevector p))",
        "#u8(65 66)",
    ),
    (
        "(let ((p (open-input-bytevector #u8(7 8)))) (list (peek-u8 p) (read-u8 p) (read-u8 p) (eof-object? (read-u8 p))))",
        "(7 7 8 #t)",
    ),
    (
        "(let ((p (open-output-bytevector))) (write-bytevector #u8(1 2 3) p) (get-output-bytevector p))",
        "#u8(1 2 3)",
    ),
]

# the display text of the value, for results holding newlines
STRING_PORTS_SHOW = [
    (
        "(parameterize ((current-output-port (open-output-string)))"
        ' (display "piece") (display " by piece ") (display "by piece.") (newline)'
        " (get-output-string (current-output-port)))",
        "piece by piece by piece.\n",
    ),
    (
        "(let ((p (open-output-string))) (newline p) (display 1 p) (newline p) (get-output-string p))",
        "\n1\n",
    ),
    ("(let ((p (open-output-string))) (write-char #\\newline p) (get-output-string p))", "\n"),
]

READ = [
    ('(read (open-input-string "(1 2 . (3))"))', "(1 2 3)"),
    ('(read (open-input-string "foo bar"))', "foo"),
    (
        '(let ((p (open-input-string "1 (a) \\"s\\" #\\\\x #(1)"))) (list (read p) (read p) (read p) (read p) (read p)))',
        '(1 (a) "s" #\\x #(1))',
    ),
    ('(eof-object? (read (open-input-string "")))', "#t"),
    ('(eof-object? (read (open-input-string "   ; only a comment")))', "#t"),
    ('(let ((p (open-input-string "x"))) (read p) (eof-object? (read p)))', "#t"),
    ("(equal? (read (open-input-string \"'a\")) ''a)", "#t"),
    (
        '(equal? (read (open-input-string "`(a ,b ,@c)")) \'(quasiquote (a (unquote b) (unquote-splicing c))))',
        "#t",
    ),
    ('(read (open-input-string "#u8(1 2)"))', "#u8(1 2)"),
    ('(read (open-input-string "#;(skipped) kept"))', "kept"),
    ('(read (open-input-string "#| block |# 5"))', "5"),
    ('(read (open-input-string "|two words|"))', "|two words|"),
    ('(read (open-input-string "1/2"))', "1/2"),
    ('(eval (read (open-input-string "(+ 1 2)")) (interaction-environment))', "3"),
    ('(symbol? (read (open-input-string "abc")))', "#t"),
    ("(eof-object? (eof-object))", "#t"),
    ("(eof-object? 'eof)", "#f"),
]

CHAR_INPUT = [
    (
        '(let ((p (open-input-string "ab"))) (list (peek-char p) (read-char p) (read-char p) (eof-object? (read-char p))))',
        "(#\\a #\\a #\\b #t)",
    ),
    ('(eof-object? (peek-char (open-input-string "")))', "#t"),
    (
        '(let ((p (open-input-string "line one\\nline two\\n"))) (list (read-line p) (read-line p) (eof-object? (read-line p))))',
        '("line one" "line two" #t)',
    ),
    (
        '(let ((p (open-input-string "a\\nb"))) (list (read-line p) (read-line p) (eof-object? (read-line p))))',
        '("a" "b" #t)',
    ),
    (
        '(let ((p (open-input-string "\\n"))) (list (read-line p) (eof-object? (read-line p))))',
        '("" #t)',
    ),
    ('(read-string 3 (open-input-string "abcdef"))', '"abc"'),
    ('(read-string 10 (open-input-string "ab"))', '"ab"'),
    ('(eof-object? (read-string 3 (open-input-string "")))', "#t"),
    ('(let ((p (open-input-string "abc"))) (read-char p) (read-string 5 p))', '"bc"'),
    # read after read-char goes on from the same position
    ('(let ((p (open-input-string "(x) y"))) (read-char p) (read p))', "x"),
    ('(char-ready? (open-input-string "a"))', "#t"),
    ('(let ((p (open-input-string "λx"))) (read-char p))', "#\\λ"),
]

PORT_PREDICATES = [
    ("(output-port? (open-output-string))", "#t"),
    ('(input-port? (open-input-string ""))', "#t"),
    ("(input-port? (open-output-string))", "#f"),
    ('(output-port? (open-input-string ""))', "#f"),
    ("(port? (current-output-port))", "#t"),
    ('(port? "not a port")', "#f"),
    ("(textual-port? (current-output-port))", "#t"),
    ('(textual-port? (open-input-string ""))', "#t"),
    ("(binary-port? (open-input-bytevector #u8()))", "#t"),
    ("(input-port? (current-input-port))", "#t"),
    ("(output-port? (current-error-port))", "#t"),
    ('(let ((p (open-input-string "x"))) (close-port p) (input-port-open? p))', "#f"),
    ('(input-port-open? (open-input-string "x"))', "#t"),
    ("(let ((p (open-output-string))) (close-output-port p) (output-port-open? p))", "#f"),
    ("(flush-output-port) 'flushed", "flushed"),
]

SYSTEM = [
    ("(list? (features))", "#t"),
    ("(and (memq 'r7rs (features)) #t)", "#t"),
    ("(real? (current-second))", "#t"),
    ("(inexact? (current-second))", "#t"),
    ("(> (current-second) 1.6e9)", "#t"),
    ("(exact-integer? (current-jiffy))", "#t"),
    ("(exact-integer? (jiffies-per-second))", "#t"),
    ("(positive? (jiffies-per-second))", "#t"),
    ("(let ((a (current-jiffy)) (b (current-jiffy))) (<= a b))", "#t"),
    ("(list? (command-line))", "#t"),
    ('(get-environment-variable "GRL_SURELY_UNDEFINED_VARIABLE_12345")', "#f"),
    ("(list? (get-environment-variables))", "#t"),
]

# (source, what it prints to standard output)
STDOUT = [
    ('(write "a\\"b")', '"a\\"b"'),
    ('(display "a\\"b")', 'a"b'),
    ("(write #\\a)", "#\\a"),
    ("(display #\\a)", "a"),
    ("(write #\\space)", "#\\space"),
    ('(write \'(1 "two" #\\3))', '(1 "two" #\\3)'),
    ('(display \'(1 "two" #\\3))', "(1 two 3)"),
    ("(newline)", "\n"),
    ('(write-string "abc")', "abc"),
    ("(write-char #\\x)", "x"),
    ("(write 1.5)", "1.5"),
    ("(write 1/3)", "1/3"),
    ("(display 'sym)", "sym"),
    ("(write '|a b|)", "|a b|"),
    ("(display '|a b|)", "a b"),
    ('(write (string->symbol "hello world"))', "|hello world|"),
    ("(write '(a . b))", "(a . b)"),
    ('(write #(1 "x"))', '#(1 "x")'),
    ('(display #(1 "x"))', "#(1 x)"),
    ("(write #u8(1 2))", "#u8(1 2)"),
    ("(write #t) (write #f)", "#t#f"),
    ("(display 1) (newline) (display 2)", "1\n2"),
    ('(write "tab\\there")', '"tab\\there"'),
    ("(write (integer->char 955))", "#\\λ"),
    ('(display "λ")', "λ"),
    ("(for-each display '(1 2 3))", "123"),
    ("(write (list 1.0 -2.5 +inf.0))", "(1.0 -2.5 +inf.0)"),
    ("(write (expt 2 70))", "1180591620717411303424"),
    ("(write-shared 'x)", "x"),
    ("(write-simple '(1 2))", "(1 2)"),
]


@pytest.mark.parametrize("src, expected", EVAL)
def test_eval(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", STRING_PORTS)
def test_string_ports(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", STRING_PORTS_SHOW)
def test_string_ports_with_newlines(show, src, expected):
    assert show(src) == expected


@pytest.mark.parametrize("src, expected", READ)
def test_read(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", CHAR_INPUT)
def test_character_input(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", PORT_PREDICATES)
def test_port_predicates(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", SYSTEM)
def test_system_interface(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", STDOUT)
def test_output_to_stdout(interp, capsys, src, expected):
    interp.eval_string(src, source="<test>")
    assert capsys.readouterr().out == expected


# datum labels: R7RS fixes their syntax (#n= and #n#) but not which numbers are used
LABELED = [
    # write terminates on circular structure, using datum labels
    (
        "(let ((p (open-output-string)) (x (list 1 2))) (set-cdr! (cdr x) x) (write x p) (get-output-string p))",
        r"#(\d+)=\(1 2 \. #\1#\)",
    ),
    (
        "(let ((p (open-output-string)) (v (vector 1 2))) (vector-set! v 0 v) (write v p) (get-output-string p))",
        r"#(\d+)=#\(#\1# 2\)",
    ),
    # write-shared labels shared structure even when it is not circular
    (
        "(let ((p (open-output-string)) (x (list 1))) (write-shared (list x x) p) (get-output-string p))",
        r"\(#(\d+)=\(1\) #\1#\)",
    ),
]


@pytest.mark.parametrize("src, pattern", LABELED)
def test_datum_labels(show, src, pattern):
    import re

    assert re.fullmatch(pattern, show(src))


def test_output_goes_to_sys_stdout_as_it_is_when_writing(interp, capsys, monkeypatch):
    import io
    import sys

    interp.eval_string('(display "first")', source="<test>")
    buffer = io.StringIO()
    monkeypatch.setattr(sys, "stdout", buffer)
    interp.eval_string('(display "second")', source="<test>")
    monkeypatch.undo()
    assert buffer.getvalue() == "second"
    assert capsys.readouterr().out == "first"


def test_display_to_a_port_does_not_touch_stdout(interp, capsys):
    interp.eval_string('(define p (open-output-string)) (display "quiet" p)', source="<test>")
    assert capsys.readouterr().out == ""
    from grl.reader import display_string

    assert display_string(interp.eval_string("(get-output-string p)", source="<test>")) == "quiet"


def test_eval_in_interaction_environment_sees_later_top_level_definitions(interp):
    interp.eval_string(
        "(define (ev-it) (eval '(later-var) (interaction-environment)))", source="<test>"
    )
    interp.eval_string("(define (later-var) 'defined-later)", source="<test>")
    from grl.reader import write_string

    assert write_string(interp.eval_string("(ev-it)", source="<test>")) == "defined-later"


def test_a_syntax_error_in_read_is_a_read_error_not_a_python_one(err):
    err('(read (open-input-string "(1 . )"))')


def test_reading_a_file(interp, tmp_path):
    path = tmp_path / "data.txt"
    path.write_text("(a b) 42\nsecond line\n")
    from grl.reader import write_string

    src = (
        f'(define p (open-input-file "{path}"))'
        "(define first (read p)) (define n (read p)) (read-char p)"
        "(define line (read-line p)) (close-input-port p) (list first n line)"
    )
    assert write_string(interp.eval_string(src, source="<test>")) == '((a b) 42 "second line")'


def test_writing_a_file(interp, tmp_path):
    path = tmp_path / "out.txt"
    interp.eval_string(
        f'(call-with-output-file "{path}" (lambda (p) (write \'(1 "x") p) (newline p)))',
        source="<test>",
    )
    assert path.read_text() == '(1 "x")\n'


def test_with_output_to_string_port_by_parameterize(interp, capsys):
    from grl.reader import display_string

    got = interp.eval_string(
        "(define p (open-output-string))"
        "(parameterize ((current-output-port p)) (write 'inside))"
        "(display 'outside)"
        "(get-output-string p)",
        source="<test>",
    )
    assert display_string(got) == "inside"
    assert capsys.readouterr().out == "outside"


@pytest.mark.parametrize(
    "src, message",
    [
        ("(flush-output-port 5)", "flush-output-port: expected an output port, got 5"),
        (
            '(flush-output-port (open-input-string ""))',
            "flush-output-port: expected an output port, got #<textual input port string>",
        ),
        ('(read-u8 (open-input-string ""))', "read-u8: expected a binary input port"),
        ("(write-u8 1 5)", "write-u8: expected a binary output port (argument 2), got 5"),
    ],
)
def test_a_port_of_the_wrong_kind_is_named_in_the_message(err, src, message):
    # flush-output-port said "expected a output port" before
    assert err(src).message.startswith(message)
