"""R7RS-small §6.3-§6.9: booleans, pairs and lists, symbols, characters, strings, vectors, bytevectors."""

from __future__ import annotations

import pytest

BOOLEANS = [
    ("#t", "#t"),
    ("#f", "#f"),
    ("#true", "#t"),
    ("#false", "#f"),
    ("'#f", "#f"),
    ("(not #t)", "#f"),
    ("(not 3)", "#f"),
    ("(not (list 3))", "#f"),
    ("(not #f)", "#t"),
    ("(not '())", "#f"),
    ("(not (list))", "#f"),
    ("(not 'nil)", "#f"),
    ("(not 0)", "#f"),
    ("(boolean? #f)", "#t"),
    ("(boolean? 0)", "#f"),
    ("(boolean? '())", "#f"),
    ("(boolean=? #t #t)", "#t"),
    ("(boolean=? #f #t)", "#f"),
    ("(boolean=? #f #f #f)", "#t"),
]

PAIRS = [
    ("(pair? '(a . b))", "#t"),
    ("(pair? '(a b c))", "#t"),
    ("(pair? '())", "#f"),
    ("(pair? '#(a b))", "#f"),
    ("(cons 'a '())", "(a)"),
    ("(cons '(a) '(b c d))", "((a) b c d)"),
    ('(cons "a" \'(b c))', '("a" b c)'),
    ("(cons 'a 3)", "(a . 3)"),
    ("(cons '(a b) 'c)", "((a b) . c)"),
    ("(car '(a b c))", "a"),
    ("(car '((a) b c d))", "(a)"),
    ("(car '(1 . 2))", "1"),
    ("(cdr '((a) b c d))", "(b c d)"),
    ("(cdr '(1 . 2))", "2"),
    ("(let ((x (list 1 2))) (set-car! x 9) x)", "(9 2)"),
    ("(let ((x (list 1 2))) (set-cdr! x 3) x)", "(1 . 3)"),
    ("(caar '((1) 2))", "1"),
    ("(cadr '(1 2 3))", "2"),
    ("(cdar '((1 . 5)))", "5"),
    ("(cddr '(1 2 3))", "(3)"),
    ("(caddr '(1 2 3))", "3"),
    ("(cdddr '(1 2 3 4))", "(4)"),
    ("(cadddr '(1 2 3 4))", "4"),
    ("(null? '())", "#t"),
    ("(null? '(a))", "#f"),
    ("(null? #f)", "#f"),
    ("(list? '(a b c))", "#t"),
    ("(list? '())", "#t"),
    ("(list? '(a . b))", "#f"),
    ("(list? #(1))", "#f"),
    # a circular list is not a list, and list? terminates on it
    ("(let ((x (list 'a))) (set-cdr! x x) (list? x))", "#f"),
    ("(make-list 2 3)", "(3 3)"),
    ("(length (make-list 3))", "3"),
    ("(list 'a (+ 3 4) 'c)", "(a 7 c)"),
    ("(list)", "()"),
    ("(length '(a b c))", "3"),
    ("(length '(a (b) (c d e)))", "3"),
    ("(length '())", "0"),
    ("(append '(x) '(y))", "(x y)"),
    ("(append '(a) '(b c d))", "(a b c d)"),
    ("(append '(a (b)) '((c)))", "(a (b) (c))"),
    ("(append '(a b) '(c . d))", "(a b c . d)"),
    ("(append '() 'a)", "a"),
    ("(append)", "()"),
    ("(append '(1) '() '(2 3))", "(1 2 3)"),
    # append shares its last argument and copies the others
    ("(let ((x (list 3))) (eq? x (cdr (append '(1) x))))", "#t"),
    ("(let* ((x (list 1)) (y (append x '(2)))) (set-car! y 9) x)", "(1)"),
    ("(reverse '(a b c))", "(c b a)"),
    ("(reverse '(a (b c) d (e (f))))", "((e (f)) d (b c) a)"),
    ("(reverse '())", "()"),
    ("(list-tail '(a b c d) 2)", "(c d)"),
    ("(list-tail '(a b) 0)", "(a b)"),
    ("(list-ref '(a b c d) 2)", "c"),
    ("(list-ref '(a b c d) (exact (round 1.8)))", "c"),
    ("(let ((ls (list 'one 'two 'five!))) (list-set! ls 2 'three) ls)", "(one two three)"),
    ("(memq 'a '(a b c))", "(a b c)"),
    ("(memq 'b '(a b c))", "(b c)"),
    ("(memq 'a '(b c d))", "#f"),
    ("(memq (list 'a) '(b (a) c))", "#f"),
    ("(member (list 'a) '(b (a) c))", "((a) c)"),
    ('(member "B" \'("a" "b" "c") string-ci=?)', '("b" "c")'),
    ("(memv 101 '(100 101 102))", "(101 102)"),
    ("(member 2.0 '(1 2 3) =)", "(2 3)"),
    ("(member 2.0 '(1 2 3))", "#f"),
    ("(memv 1/2 (list 0.5 1/2))", "(1/2)"),
    ("(assq 'a '((a 1) (b 2) (c 3)))", "(a 1)"),
    ("(assq 'b '((a 1) (b 2) (c 3)))", "(b 2)"),
    ("(assq 'd '((a 1) (b 2) (c 3)))", "#f"),
    ("(assq (list 'a) '(((a)) ((b)) ((c))))", "#f"),
    ("(assoc (list 'a) '(((a)) ((b)) ((c))))", "((a))"),
    ("(assoc 2.0 '((1 1) (2 4) (3 9)) =)", "(2 4)"),
    ("(assoc 2.0 '((1 a) (2 b)) =)", "(2 b)"),
    ("(assv 5 '((2 3) (5 7) (11 13)))", "(5 7)"),
    ("(assv 5.0 '((2 3) (5 7)))", "#f"),
    ("(let* ((a (list 1 2 3)) (b (list-copy a))) (set-car! b 9) (list a b))", "((1 2 3) (9 2 3))"),
    ("(let ((a (list 1 2))) (eq? a (list-copy a)))", "#f"),
    ("(list-copy '())", "()"),
    ("(list-copy '(1 2 . 3))", "(1 2 . 3)"),
    ("(list-copy 5)", "5"),
    # a list is written with the dotted tail only where it is improper
    ("(cons 1 (cons 2 '()))", "(1 2)"),
    ("(cons 1 (cons 2 3))", "(1 2 . 3)"),
]

# R7RS writes symbols that need it between bars, |hello world| (guile 3.0.8: #{hello world}#)
SYMBOLS = [
    ("(symbol? 'foo)", "#t"),
    ("(symbol? (car '(a b)))", "#t"),
    ('(symbol? "bar")', "#f"),
    ("(symbol? 'nil)", "#t"),
    ("(symbol? '())", "#f"),
    ("(symbol? #f)", "#f"),
    ("(symbol=? 'a 'a 'a)", "#t"),
    ("(symbol=? 'a 'b)", "#f"),
    ("(symbol->string 'flying-fish)", '"flying-fish"'),
    ("(symbol->string 'abc)", '"abc"'),
    # symbols are case-sensitive
    ("(symbol->string 'Martin)", '"Martin"'),
    ('(symbol->string (string->symbol "Malvina"))', '"Malvina"'),
    ('(string->symbol "mISSISSIppi")', "mISSISSIppi"),
    ('(string->symbol "hello world")', "|hello world|"),
    ("'|foo bar|", "|foo bar|"),
    ("(symbol->string '|a b|)", '"a b"'),
    ("(eq? '|abc| 'abc)", "#t"),
    ("'|abc|", "abc"),
    ('(string->symbol "")', "||"),
    ("'...", "..."),
    ("'->x", "->x"),
    ("'+", "+"),
    ("(symbol? '-)", "#t"),
    ('(string->symbol "λ")', "λ"),
]

CHARS = [
    ("(char? #\\a)", "#t"),
    ('(char? "a")', "#f"),
    ("#\\a", "#\\a"),
    ("#\\A", "#\\A"),
    ("#\\space", "#\\space"),
    ("#\\newline", "#\\newline"),
    ("#\\x41", "#\\A"),
    ("#\\(", "#\\("),
    ("(char->integer #\\space)", "32"),
    ("(char->integer #\\newline)", "10"),
    ("(char->integer #\\tab)", "9"),
    ("(char->integer #\\null)", "0"),
    ("(char->integer #\\alarm)", "7"),
    ("(char->integer #\\backspace)", "8"),
    ("(char->integer #\\delete)", "127"),
    ("(char->integer #\\escape)", "27"),
    ("(char->integer #\\return)", "13"),
    ("(char->integer #\\a)", "97"),
    ("(char->integer #\\x3bb)", "955"),
    ("(integer->char 955)", "#\\λ"),
    ("(integer->char 65)", "#\\A"),
    ("(char<? #\\a #\\b #\\c)", "#t"),
    ("(char<? #\\a #\\c #\\b)", "#f"),
    ("(char=? #\\a #\\a)", "#t"),
    ("(char=? #\\a #\\A)", "#f"),
    ("(char>? #\\b #\\a)", "#t"),
    ("(char<=? #\\a #\\a #\\b)", "#t"),
    ("(char>=? #\\a #\\b)", "#f"),
    ("(char-ci=? #\\a #\\A)", "#t"),
    ("(char-ci<? #\\a #\\B)", "#t"),
    ("(char-alphabetic? #\\a)", "#t"),
    ("(char-alphabetic? #\\3)", "#f"),
    ("(char-alphabetic? #\\λ)", "#t"),
    ("(char-numeric? #\\3)", "#t"),
    ("(char-numeric? #\\a)", "#f"),
    ("(char-whitespace? #\\space)", "#t"),
    ("(char-whitespace? #\\tab)", "#t"),
    ("(char-whitespace? #\\a)", "#f"),
    ("(char-upper-case? #\\A)", "#t"),
    ("(char-upper-case? #\\a)", "#f"),
    ("(char-lower-case? #\\A)", "#f"),
    ("(char-lower-case? #\\a)", "#t"),
    ("(digit-value #\\3)", "3"),
    ("(digit-value #\\x0664)", "4"),
    ("(digit-value #\\x0AE6)", "0"),
    ("(digit-value #\\a)", "#f"),
    ("(char-upcase #\\a)", "#\\A"),
    ("(char-upcase #\\A)", "#\\A"),
    ("(char-upcase #\\1)", "#\\1"),
    # ß has no one-character upper case: char-upcase leaves it (Python's "ß".upper() is "SS")
    ("(char-upcase #\\ß)", "#\\ß"),
    ("(char-upcase #\\λ)", "#\\Λ"),
    ("(char-upcase #\\ä)", "#\\Ä"),
    ("(char-downcase #\\A)", "#\\a"),
    ("(char-downcase #\\Σ)", "#\\σ"),
    ("(char-downcase #\\a)", "#\\a"),
    ("(char-foldcase #\\A)", "#\\a"),
    ("(char-foldcase #\\a)", "#\\a"),
]

STRINGS = [
    ('(string? "a")', "#t"),
    ("(string? #\\a)", "#f"),
    ("(string? 'a)", "#f"),
    ("(make-string 3 #\\a)", '"aaa"'),
    ("(string-length (make-string 4))", "4"),
    ("(let ((s (make-string 3 #\\a))) (string-set! s 0 #\\x) s)", '"xaa"'),
    ("(string #\\a #\\b)", '"ab"'),
    ("(string)", '""'),
    ('(string-length "abc")', "3"),
    ('(string-length "")', "0"),
    ('(string-length "λμ")', "2"),
    ('(string-ref "abc" 1)', "#\\b"),
    ('(string-ref "λμ" 1)', "#\\μ"),
    ('(string=? "abc" "abc" "abc")', "#t"),
    ('(string=? "abc" "abd")', "#f"),
    ('(string<? "abc" "abd")', "#t"),
    ('(string<? "ab" "abc")', "#t"),
    ('(string<? "abc" "ab")', "#f"),
    ('(string>? "b" "a")', "#t"),
    ('(string<=? "a" "a")', "#t"),
    ('(string>=? "a" "b")', "#f"),
    ('(string-ci=? "aBc" "AbC")', "#t"),
    ('(string-ci<? "abc" "ABD")', "#t"),
    ('(string-upcase "hello")', '"HELLO"'),
    ('(string-downcase "HeLLo")', '"hello"'),
    ('(string-foldcase "ABC")', '"abc"'),
    ('(substring "hello" 1 3)', '"el"'),
    ('(substring "hello" 0 0)', '""'),
    ('(string-append "foo" "bar")', '"foobar"'),
    ('(string-append "a" "" "b" "c")', '"abc"'),
    ("(string-append)", '""'),
    ('(string->list "abc")', "(#\\a #\\b #\\c)"),
    ('(string->list "abcde" 2)', "(#\\c #\\d #\\e)"),
    ('(string->list "abcde" 1 3)', "(#\\b #\\c)"),
    ("(list->string '(#\\a #\\b))", '"ab"'),
    ("(list->string '())", '""'),
    ('(string-copy "abc")', '"abc"'),
    ('(string-copy "abcde" 1 3)', '"bc"'),
    ('(string-copy "abcde" 2)', '"cde"'),
    ('(let* ((a "abc") (b (string-copy a))) (string-set! b 0 #\\z) (list a b))', '("abc" "zbc")'),
    ('(define a "12345") (define b (string-copy "abcde")) (string-copy! b 1 a 0 2) b', '"a12de"'),
    ('(define b (string-copy "abcde")) (string-copy! b 0 "xy") b', '"xycde"'),
    ("(let ((s (make-string 3 #\\a))) (string-fill! s #\\z) s)", '"zzz"'),
    ('(let ((s (string-copy "abcde"))) (string-fill! s #\\z 1 3) s)', '"azzde"'),
    # written strings escape quotes and backslashes
    ('(string #\\a #\\" #\\\\)', '"a\\"\\\\"'),
    ('"a\\"b"', '"a\\"b"'),
    ('(string-length "a\\nb")', "3"),
    ('(string->list "\\x41;\\t")', "(#\\A #\\tab)"),
    ('(string-ref "\\\\" 0)', "#\\\\"),
    # a backslash at the end of a line continues the string without the newline and indentation
    ('"abc\\\n     def"', '"abcdef"'),
    ('(string-length "\\a\\b")', "2"),
    ('(char->integer (string-ref "\\r" 0))', "13"),
]

VECTORS = [
    ("(vector? #(1))", "#t"),
    ("(vector? '(1))", "#f"),
    ('(vector? "abc")', "#f"),
    ("(make-vector 2 'a)", "#(a a)"),
    ("(vector-length (make-vector 3))", "3"),
    ("(vector 'a 'b 'c)", "#(a b c)"),
    ("(vector)", "#()"),
    ("(vector-ref '#(1 1 2 3 5 8 13 21) 5)", "8"),
    ("(vector-length #(1 2 3))", "3"),
    (
        '(let ((vec (vector 0 \'(2 2 2 2) "Anna"))) (vector-set! vec 1 \'("Sue" "Sue")) vec)',
        '#(0 ("Sue" "Sue") "Anna")',
    ),
    ("(vector->list '#(dah dah didah))", "(dah dah didah)"),
    ("(vector->list '#(dah dah didah) 1)", "(dah didah)"),
    ("(vector->list '#(dah dah didah) 1 2)", "(dah)"),
    ("(list->vector '(dididit dah))", "#(dididit dah)"),
    ("(list->vector '())", "#()"),
    ("(vector->string #(#\\1 #\\2 #\\3))", '"123"'),
    ('(string->vector "ABC")', "#(#\\A #\\B #\\C)"),
    ("(vector-copy #(1 2 3))", "#(1 2 3)"),
    ("(vector-copy #(1 2 3) 1)", "#(2 3)"),
    ("(vector-copy #(1 2 3) 1 2)", "#(2)"),
    (
        "(let* ((a (vector 1 2)) (b (vector-copy a))) (vector-set! b 0 9) (list a b))",
        "(#(1 2) #(9 2))",
    ),
    (
        "(define a (vector 1 2 3 4 5)) (define b (vector 10 20 30 40 50)) (vector-copy! b 1 a 0 2) b",
        "#(10 1 2 40 50)",
    ),
    # overlapping copies work as if through a temporary
    ("(let ((v (vector 1 2 3 4 5))) (vector-copy! v 1 v 0 3) v)", "#(1 1 2 3 5)"),
    ("(let ((v (vector 1 2 3 4 5))) (vector-copy! v 0 v 2) v)", "#(3 4 5 4 5)"),
    ("(vector-append #(a b c) #(d e f))", "#(a b c d e f)"),
    ("(vector-append)", "#()"),
    ("(define a (vector 1 2 3 4 5)) (vector-fill! a 'smash 2 4) a", "#(1 2 smash smash 5)"),
    ("(let ((v (make-vector 3 0))) (vector-fill! v 7) v)", "#(7 7 7)"),
    ('#(1 #(2) "s" #\\c)', '#(1 #(2) "s" #\\c)'),
    ("(vector 1.5 1/2 #t)", "#(1.5 1/2 #t)"),
]

# R7RS writes bytevectors as #u8(...) (guile 3.0.8: #vu8(...))
BYTEVECTORS = [
    ("(bytevector? #u8(1))", "#t"),
    ("(bytevector? #(1))", "#f"),
    ("(make-bytevector 2 12)", "#u8(12 12)"),
    ("(bytevector-length (make-bytevector 3))", "3"),
    ("(bytevector 1 3 5 1 3 5)", "#u8(1 3 5 1 3 5)"),
    ("(bytevector)", "#u8()"),
    ("(bytevector-u8-ref '#u8(1 1 2 3 5 8 13 21) 5)", "8"),
    ("(let ((bv (bytevector 1 2 3 4))) (bytevector-u8-set! bv 1 3) bv)", "#u8(1 3 3 4)"),
    ("(bytevector-length #u8(1 2 3))", "3"),
    ("(bytevector-copy #u8(1 2 3 4 5) 2)", "#u8(3 4 5)"),
    ("(bytevector-copy #u8(1 2 3 4 5) 2 4)", "#u8(3 4)"),
    (
        "(let* ((a (bytevector 1 2)) (b (bytevector-copy a))) (bytevector-u8-set! b 0 9) (list a b))",
        "(#u8(1 2) #u8(9 2))",
    ),
    (
        "(define a (bytevector 1 2 3 4 5)) (define b (bytevector 10 20 30 40 50))"
        "(bytevector-copy! b 1 a 0 2) b",
        "#u8(10 1 2 40 50)",
    ),
    ("(bytevector-append #u8(0 1 2) #u8(3 4 5))", "#u8(0 1 2 3 4 5)"),
    ("(bytevector-append)", "#u8()"),
    ("(utf8->string #u8(#x41))", '"A"'),
    ('(string->utf8 "λ")', "#u8(206 187)"),
    ("(utf8->string #u8(206 187))", '"λ"'),
    ("(utf8->string #u8(65 66 67) 1)", '"BC"'),
    ('(string->utf8 "abc" 1 2)', "#u8(98)"),
    ("(bytevector-u8-ref #u8(255) 0)", "255"),
]

ERRORS = [
    "(car '())",
    "(cdr 5)",
    "(vector-ref (vector 1 2) 2)",
    "(vector-ref (vector 1 2) -1)",
    '(string-ref "abc" 3)',
    "(list-tail '(1 2) 3)",
    "(bytevector-u8-set! (bytevector 1) 0 256)",
    "(bytevector 1 2 300)",
    "(integer->char -1)",
    '(symbol->string "not-a-symbol")',
    '(string-append "a" \'b)',
    "(vector-set! (vector) 0 'x)",
    '(char-upcase "a")',
]


@pytest.mark.parametrize("src, expected", BOOLEANS)
def test_booleans(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", PAIRS)
def test_pairs_and_lists(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", SYMBOLS)
def test_symbols(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", CHARS)
def test_characters(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", STRINGS)
def test_strings(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", VECTORS)
def test_vectors(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", BYTEVECTORS)
def test_bytevectors(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src", ERRORS)
def test_type_and_range_errors(err, src):
    err(src)
