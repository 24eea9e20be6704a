"""R7RS 6.13 input and output: string, bytevector and file ports, the console."""

from __future__ import annotations

import pytest
from scheme_cases import Ch, check_error, prim, scm


def p(name, *args):
    return prim(name)(*args)


def text(s):
    return scm(s)


def test_string_port_round_trip():
    out = p("open-output-string")
    p("write-string", text("abc"), out)
    p("write-char", scm(Ch("d")), out)
    p("newline", out)
    p("write-string", text("0123456789"), out, 2, 4)
    assert p("get-output-string", out).s == "abcd\n23"
    assert p("get-output-string", out).s == "abcd\n23"  # reading it does not reset it
    inp = p("open-input-string", p("get-output-string", out))
    assert p("peek-char", inp) == scm(Ch("a"))
    assert p("read-char", inp) == scm(Ch("a"))
    assert p("read-string", 2, inp).s == "bc"
    assert p("read-line", inp).s == "d"
    assert p("read-line", inp).s == "23"
    assert p("eof-object?", p("read-char", inp)) is True
    assert p("eof-object?", p("peek-char", inp)) is True
    assert p("eof-object?", p("read-line", inp)) is True
    assert p("eof-object?", p("read-string", 3, inp)) is True
    assert p("char-ready?", inp) is True


def test_read_line_and_read_string_edges():
    inp = p("open-input-string", text("one\r\ntwo\n\nthree"))
    assert [p("read-line", inp).s for _ in range(4)] == ["one", "two", "", "three"]
    inp = p("open-input-string", text("abc"))
    assert p("read-string", 10, inp).s == "abc"
    assert p("read-string", 0, inp).s == ""


def test_write_and_display():
    out = p("open-output-string")
    p("write", text('a"b'), out)
    p("display", text(' a"b '), out)
    p("write", scm(Ch("x")), out)
    p("display", scm(Ch("x")), out)
    p("write", scm((1, "s", 2.5)), out)
    p("write-simple", scm((1,)), out)
    p("write-shared", scm((1,)), out)
    assert p("get-output-string", out).s == '"a\\"b" a"b #\\xx(1 "s" 2.5)(1)(1)'


def test_bytevector_ports():
    out = p("open-output-bytevector")
    p("write-u8", 1, out)
    p("write-bytevector", scm(b"\x02\x03\x04\x05"), out, 1, 3)
    data = p("get-output-bytevector", out)
    assert data == bytearray(b"\x01\x03\x04")
    inp = p("open-input-bytevector", data)
    assert p("peek-u8", inp) == 1 and p("read-u8", inp) == 1
    assert p("read-bytevector", 5, inp) == bytearray(b"\x03\x04")
    assert p("eof-object?", p("read-u8", inp)) and p("eof-object?", p("peek-u8", inp))
    assert p("eof-object?", p("read-bytevector", 2, inp))
    inp = p("open-input-bytevector", scm(b"\x07\x08\x09"))
    target = scm(b"\x00\x00\x00\x00")
    assert p("read-bytevector!", target, inp, 1) == 3
    assert target == bytearray(b"\x00\x07\x08\x09")
    assert p("u8-ready?", inp) is True


def test_port_predicates_and_closing():
    sin, sout = p("open-input-string", text("")), p("open-output-string")
    bin_ = p("open-input-bytevector", scm(b""))
    assert p("input-port?", sin) and not p("output-port?", sin) and p("port?", sout)
    assert p("textual-port?", sin) and p("binary-port?", bin_) and not p("textual-port?", bin_)
    assert not p("port?", text("x")) and not p("input-port?", 5)
    assert p("input-port-open?", sin) is True and p("output-port-open?", sin) is False
    p("close-port", sin)
    assert p("input-port-open?", sin) is False
    p("close-output-port", sout)
    assert p("output-port-open?", sout) is False
    from grl.errors import SchemeError

    with pytest.raises(SchemeError, match="closed"):
        p("read-char", sin)
    with pytest.raises(SchemeError, match="closed"):
        p("write-char", scm(Ch("a")), sout)
    with pytest.raises(SchemeError, match="close-input-port: expected an input port"):
        p("close-input-port", sout)
    assert "input port" in sin.scheme_repr()


@pytest.mark.parametrize(
    ("name", "args", "fragment"),
    [
        ("read-char", (5,), "read-char: expected a textual input port, got 5"),
        ("write-char", (Ch("a"), 5), "write-char: expected a textual output port (argument 2)"),
        ("write-char", ("a",), "write-char: expected a character"),
        ("write-string", (Ch("a"),), "write-string: expected a string"),
        ("open-input-string", (5,), "open-input-string: expected a string"),
        ("read-string", (-1,), "read-string: expected an exact non-negative integer"),
        ("write-u8", (256,), "write-u8: expected an exact integer from 0 to 255"),
        ("get-output-string", (5,), "get-output-string: expected a string output port"),
    ],
)
def test_errors(name, args, fragment):
    check_error(name, args, fragment)


def test_kind_mismatches():
    from grl.errors import SchemeError

    bout = p("open-output-bytevector")
    with pytest.raises(SchemeError, match="expected a textual output port"):
        p("write-char", scm(Ch("a")), bout)
    with pytest.raises(SchemeError, match="expected a binary input port"):
        p("read-u8", p("open-input-string", text("a")))
    with pytest.raises(SchemeError, match="expected a bytevector output port"):
        p("get-output-bytevector", p("open-output-string"))


def test_console_writes_to_the_current_sys_stdout(capsys):
    p("display", text("hello"))
    p("newline")
    p("write", text("hi"))
    p("write-char", scm(Ch("!")), p("current-output-port"))
    p("flush-output-port")
    p("display", text("oops"), p("current-error-port"))
    captured = capsys.readouterr()
    assert captured.out == 'hello\n"hi"!'
    assert captured.err == "oops"


def test_current_port_parameters():
    from grl.scheme.primitives import Parameter

    param = prim("current-output-port")
    assert isinstance(param, Parameter)
    out = p("open-output-string")
    saved = param.value
    param.value = out  # what parameterize does
    try:
        p("display", text("captured"))
        p("write-string", text("!"))
    finally:
        param.value = saved
    assert p("get-output-string", out).s == "captured!"


def test_console_input_reads_the_current_sys_stdin(monkeypatch):
    import io

    monkeypatch.setattr("sys.stdin", io.StringIO("ab\ncd\n"))
    assert p("read-char") == scm(Ch("a"))
    assert p("read-line").s == "b"
    assert p("peek-char") == scm(Ch("c"))
    assert p("read-line").s == "cd"
    assert p("eof-object?", p("read-char"))


def test_files(tmp_path):
    name = text(str(tmp_path / "out.txt"))
    out = p("open-output-file", name)
    p("write-string", text("line 1\nλ line 2\n"), out)
    p("close-port", out)
    assert p("file-exists?", name) is True
    inp = p("open-input-file", name)
    assert p("read-line", inp).s == "line 1"
    assert p("read-line", inp).s == "λ line 2"
    assert p("eof-object?", p("read-line", inp))
    p("close-input-port", inp)
    binary = text(str(tmp_path / "out.bin"))
    bout = p("open-binary-output-file", binary)
    p("write-bytevector", scm(b"\x00\xff"), bout)
    p("close-port", bout)
    bin_ = p("open-binary-input-file", binary)
    assert p("read-bytevector", 10, bin_) == bytearray(b"\x00\xff")
    p("delete-file", binary)
    assert p("file-exists?", binary) is False


def test_call_with_and_with_files(tmp_path):
    name = text(str(tmp_path / "f.txt"))
    ports = []

    def writer(port):
        ports.append(port)
        p("write-string", text("written"), port)
        return 42

    assert p("call-with-output-file", name, writer) == 42
    assert p("output-port-open?", ports[0]) is False  # closed when the procedure returns
    assert p("call-with-input-file", name, lambda port: p("read-line", port)).s == "written"
    p("with-output-to-file", name, lambda: p("display", text("via parameter")))
    assert p("with-input-from-file", name, lambda: p("read-line")).s == "via parameter"
    assert prim("current-output-port")().name == "console"
    sp = p("open-input-string", text("x"))
    assert p("call-with-port", sp, lambda port: p("read-char", port)) == scm(Ch("x"))
    assert p("input-port-open?", sp) is False


def test_file_errors_are_file_errors(tmp_path):
    from grl.errors import SchemeError

    missing = text(str(tmp_path / "no" / "such.txt"))
    for name in ("open-input-file", "open-output-file", "open-binary-input-file", "delete-file"):
        with pytest.raises(SchemeError) as info:
            p(name, missing)
        assert info.value.category == "file"
        assert name in info.value.message
        assert info.value.payload is info.value  # an error object, as a guard sees it


def test_eof_object():
    from grl.reader.datum import EOF

    assert p("eof-object") is EOF and p("eof-object?", EOF) and not p("eof-object?", text(""))


def test_read_from_a_string_port():
    inp = p("open-input-string", text('(a . b) 42 "s" #\\x ; comment\n  sym'))
    from grl.reader.datum import EOF, sym

    first = p("read", inp)
    assert first.car is sym("a") and first.cdr is sym("b")
    assert p("read", inp) == 42
    assert p("read", inp).s == "s"
    assert p("read", inp) == scm(Ch("x"))
    assert p("read", inp) is sym("sym")
    assert p("read", inp) is EOF
    assert p("read", inp) is EOF


def test_read_mixes_with_read_char():
    inp = p("open-input-string", text("abc def"))
    from grl.reader.datum import sym

    assert p("read", inp) is sym("abc")
    assert p("read-char", inp) == scm(Ch(" "))
    assert p("read", inp) is sym("def")


def test_read_errors_are_read_errors():
    from grl.errors import SchemeError

    for source in ("(1 2", ")", '"abc'):
        with pytest.raises(SchemeError) as info:
            p("read", p("open-input-string", text(source)))
        assert info.value.category == "read"


def test_read_reports_positions_in_the_whole_input():
    from grl.errors import SchemeError

    inp = p("open-input-string", text("1\n2\n  (3"))
    p("read", inp)
    p("read", inp)
    with pytest.raises(SchemeError) as info:
        p("read", inp)
    assert info.value.span is None or info.value.span.line == 3


def test_read_from_the_console_waits_for_a_complete_datum(monkeypatch):
    import io

    from grl.reader.datum import sym

    monkeypatch.setattr("sys.stdin", io.StringIO("(a\n b)\n\n  c\n"))
    first = p("read")
    assert first.car is sym("a") and first.cdr.car is sym("b")
    assert p("read") is sym("c")
    assert p("eof-object?", p("read"))


@pytest.mark.parametrize(
    ("name", "arity"),
    [
        ("read", (0, 1)),
        ("write", (1, 2)),
        ("display", (1, 2)),
        ("newline", (0, 1)),
        ("write-string", (1, 4)),
        ("read-string", (1, 2)),
        ("write-bytevector", (1, 4)),
        ("read-bytevector!", (1, 4)),
        ("call-with-port", (2, 2)),
        ("open-output-string", (0, 0)),
    ],
)
def test_arity(name, arity):
    assert prim(name).arity == arity


@pytest.mark.parametrize("k", [4090, 4093, 4094, 4095, 4096, 4097, 8190])
def test_read_across_chunk_boundaries(k):
    # `read` gives the reader a growing chunk of the text: a datum cut by the end of
    # a chunk (a symbol, a character name, a number) must still be read whole.
    from grl.reader.datum import EOF

    source = "x" * k + ' #\\space abcdefgh 12345 (a\n b) "s"'
    inp = p("open-input-string", text(source))
    got = []
    while (d := p("read", inp)) is not EOF:
        got.append(d)
    assert len(got) == 6
    assert got[0].name == "x" * k and got[1] == scm(Ch(" ")) and got[3] == 12345
    assert got[5].s == "s"
