"""R7RS input and output (6.13.2, 6.13.3): reading and writing through ports.

The optional port argument of each procedure defaults to the current port parameter.
"""

from __future__ import annotations

from grl.errors import GrlSyntaxError
from grl.reader.datum import EOF, UNSPECIFIED, Char, MString
from grl.scheme.conditions import error_object
from grl.scheme.lib.args import char_arg, exact_nonneg, span, string_arg
from grl.scheme.lib.bytevectors import byte, bytevector_arg
from grl.scheme.lib.ports import (
    BinaryInputPort,
    BinaryOutputPort,
    OutputPort,
    TextInputPort,
    TextOutputPort,
    current_input_port,
    current_output_port,
    port_arg,
)
from grl.scheme.primitives import primitive

# --- textual input ----------------------------------------------------------------------


def _text_in(proc: str, port: object, position: int | None = 1) -> TextInputPort:
    return port_arg(proc, port, current_input_port, TextInputPort, position)


_FIRST_CHUNK = 4096


def read_datum(port: TextInputPort) -> object:
    """The next datum of `port` (EOF at its end); the port advances past it.

    The reader is given a chunk of the unread text that grows until it holds the
    whole datum, so reading a long text datum by datum costs time in proportion
    to its length, not to its length times the number of data.
    """
    port.refresh()
    port.sync()
    size = _FIRST_CHUNK
    while True:
        rest = len(port.buffer) - port.pos
        whole = size >= rest
        outcome = _read_chunk(port, size, final=whole and not port.more_possible())
        if outcome is not None:
            return outcome[0]
        if not whole:
            size *= 2
        elif not port.more():
            # The stream ended after all: read what there is, errors included.
            last = _read_chunk(port, rest, final=True)
            assert last is not None  # final: a datum, or the read error raised
            return last[0]


def _read_chunk(port: TextInputPort, size: int, final: bool) -> tuple[object] | None:
    """(datum,) read from the next `size` characters, or None if more text is needed."""
    from grl.reader.reader import read_first

    chunk = port.buffer[port.pos : port.pos + size]
    # Pad with the lines and columns already consumed, so spans and error positions
    # are those of the whole input, not of the unread rest.
    pad = "\n" * port.line + " " * port.col
    try:
        datum, end = read_first(pad + chunk, port.source)
    except GrlSyntaxError as e:
        # A cut can make a datum look unfinished or wrong (`#\\spa` for `#\\space`).
        if final:
            raise _read_error(e) from None
        return None
    end -= len(pad)
    # A datum that reaches the end of the chunk may go on after it (a symbol cut).
    if not final and (datum is EOF or end >= len(chunk)):
        return None
    port.pos += max(end, 0)
    return (datum,)


def _read_error(e: GrlSyntaxError) -> Exception:
    err = error_object(f"read: {e.message}", (), category="read")
    err.span = e.span
    return err


@primitive("read", 0, 1)
def read(port: object = None) -> object:
    return read_datum(_text_in("read", port, None))


def _char_or_eof(ch: str | None) -> object:
    return EOF if ch is None else Char(ch)


@primitive("read-char", 0, 1)
def read_char(port: object = None) -> object:
    return _char_or_eof(_text_in("read-char", port, None).read_char())


@primitive("peek-char", 0, 1)
def peek_char(port: object = None) -> object:
    return _char_or_eof(_text_in("peek-char", port, None).peek_char())


@primitive("read-line", 0, 1)
def read_line(port: object = None) -> object:
    line = _text_in("read-line", port, None).read_line()
    return EOF if line is None else MString(line)


@primitive("read-string", 1, 2)
def read_string(k: object, port: object = None) -> object:
    n = exact_nonneg("read-string", k, 1)
    text = _text_in("read-string", port, 2).read_string(n)
    return EOF if text is None else MString(text)


@primitive("char-ready?", 0, 1)
def char_ready(port: object = None) -> bool:
    _text_in("char-ready?", port, None)
    return True  # string and file ports never block; the console is read by lines


# --- textual output ---------------------------------------------------------------------


def _text_out(proc: str, port: object, position: int | None = 2) -> TextOutputPort:
    return port_arg(proc, port, current_output_port, TextOutputPort, position)


def _printer(proc: str, to_text_name: str) -> None:
    def write_with(obj: object, port: object = None) -> object:
        from grl.reader import printer

        out = _text_out(proc, port)
        out.write(getattr(printer, to_text_name)(obj))
        return UNSPECIFIED

    write_with.__name__ = proc.replace("-", "_")
    primitive(proc, 1, 2)(write_with)


_printer("write", "write_string")
_printer("write-shared", "write_shared_string")
_printer("write-simple", "write_simple_string")
_printer("display", "display_string")


@primitive("newline", 0, 1)
def newline(port: object = None) -> object:
    _text_out("newline", port, None).write("\n")
    return UNSPECIFIED


@primitive("write-char", 1, 2)
def write_char(char: object, port: object = None) -> object:
    ch = char_arg("write-char", char, 1)
    _text_out("write-char", port).write(ch)
    return UNSPECIFIED


@primitive("write-string", 1, 4)
def write_string(
    s: object, port: object = None, start: object = None, end: object = None
) -> object:
    text = string_arg("write-string", s, 1).s
    out = _text_out("write-string", port)
    i, j = span("write-string", len(text), "string", start, end, position=3)
    out.write(text[i:j])
    return UNSPECIFIED


@primitive("flush-output-port", 0, 1)
def flush_output_port(port: object = None) -> object:
    port_arg("flush-output-port", port, current_output_port, OutputPort).flush()
    return UNSPECIFIED


# --- binary input -----------------------------------------------------------------------


def _bin_in(proc: str, port: object, position: int | None = 1) -> BinaryInputPort:
    return port_arg(proc, port, current_input_port, BinaryInputPort, position)


@primitive("read-u8", 0, 1)
def read_u8(port: object = None) -> object:
    piece = _bin_in("read-u8", port, None).read(1)
    return piece[0] if piece else EOF


@primitive("peek-u8", 0, 1)
def peek_u8(port: object = None) -> object:
    p = _bin_in("peek-u8", port, None)
    return p.data[p.pos] if p.pos < len(p.data) else EOF


@primitive("u8-ready?", 0, 1)
def u8_ready(port: object = None) -> bool:
    _bin_in("u8-ready?", port, None)
    return True


@primitive("read-bytevector", 1, 2)
def read_bytevector(k: object, port: object = None) -> object:
    n = exact_nonneg("read-bytevector", k, 1)
    piece = _bin_in("read-bytevector", port, 2).read(n)
    return bytearray(piece) if piece or n == 0 else EOF


@primitive("read-bytevector!", 1, 4)
def read_bytevector_into(
    bytevector: object, port: object = None, start: object = None, end: object = None
) -> object:
    bv = bytevector_arg("read-bytevector!", bytevector, 1)
    p = _bin_in("read-bytevector!", port, 2)
    i, j = span("read-bytevector!", len(bv), "bytevector", start, end, position=3)
    piece = p.read(j - i)
    if not piece and j > i:
        return EOF
    bv[i : i + len(piece)] = piece
    return len(piece)


# --- binary output ----------------------------------------------------------------------


def _bin_out(proc: str, port: object, position: int | None = 2) -> BinaryOutputPort:
    return port_arg(proc, port, current_output_port, BinaryOutputPort, position)


@primitive("write-u8", 1, 2)
def write_u8(x: object, port: object = None) -> object:
    value = byte("write-u8", x, 1)
    _bin_out("write-u8", port).write(bytes((value,)))
    return UNSPECIFIED


@primitive("write-bytevector", 1, 4)
def write_bytevector(
    bytevector: object, port: object = None, start: object = None, end: object = None
) -> object:
    bv = bytevector_arg("write-bytevector", bytevector, 1)
    out = _bin_out("write-bytevector", port)
    i, j = span("write-bytevector", len(bv), "bytevector", start, end, position=3)
    out.write(bytes(bv[i:j]))
    return UNSPECIFIED
