"""R7RS ports (6.13): the port classes, the current-port parameters, string and
bytevector ports, and closing.

Textual input ports hold their text in a buffer; a port over a stream (the console)
refills it a line at a time. Console ports look up `sys.stdin`/`sys.stdout`/
`sys.stderr` each time they are used, so a host (or pytest) that swaps those streams
is honoured. The read and write procedures are in `portio.py`, file ports in `files.py`.
"""

from __future__ import annotations

import itertools
import sys
from collections.abc import Callable
from typing import IO, TypeVar

from grl.reader.datum import EOF, UNSPECIFIED, MString
from grl.scheme.lib.args import string_arg
from grl.scheme.lib.bytevectors import bytevector_arg
from grl.scheme.primitives import PRIMITIVES, Parameter, fail, primitive, wrong_type

_string_ports = itertools.count(1)


class Port:
    """A Scheme port. Subclasses say which directions and which kind of data, and
    `what` the port is called in a message (`read-char: expected a textual input port`)."""

    is_input = False
    is_output = False
    textual = True
    what = "a port"

    def __init__(self, name: str) -> None:
        self.name = name
        self.is_open = True

    def close(self) -> None:
        self.is_open = False

    def scheme_repr(self) -> str:
        kind = "textual" if self.textual else "binary"
        direction = "input" if self.is_input else "output"
        state = "" if self.is_open else " (closed)"
        return f"#<{kind} {direction} port {self.name}{state}>"


class TextInputPort(Port):
    """Characters from a string, a file's text, or a stream read line by line."""

    is_input = True
    what = "a textual input port"

    def __init__(
        self,
        text: str = "",
        name: str = "string",
        stream: Callable[[], IO[str]] | None = None,
        source: str | None = None,
    ) -> None:
        super().__init__(name)
        # The source name of what `read` reads here; each string port has its own, as
        # the reader registers the text under it for error excerpts.
        self.source = source or f"<string port {next(_string_ports)}>"
        self.buffer = text
        self.pos = 0
        self._stream = stream
        self._reading: IO[str] | None = None  # the stream the buffer came from
        # Where buffer[mark] is in the whole input (0-based line and column), so that
        # `read` can report the true position of what it reads.
        self.mark = 0
        self.line = 0
        self.col = 0

    def refresh(self) -> None:
        """Forget what was buffered from a stream that is no longer the current one."""
        if self._stream is not None and self._stream() is not self._reading:
            self._reading = self._stream()
            self.buffer = ""
            self.pos = self.mark = self.line = self.col = 0

    def more_possible(self) -> bool:
        """Whether the stream might still add text (a string port's text is all there)."""
        return self._stream is not None

    def more(self) -> bool:
        """Append the next line of the stream to the buffer; False at its end."""
        if self._stream is None:
            return False
        line = self._stream().readline()
        if not line:
            return False
        self.sync()
        self.buffer = self.buffer[self.pos :] + line  # drop what was consumed
        self.pos = self.mark = 0
        return True

    def sync(self) -> None:
        """Account for the text consumed since the last sync in `line` and `col`."""
        chunk = self.buffer[self.mark : self.pos]
        newlines = chunk.count("\n")
        if newlines:
            self.line += newlines
            self.col = len(chunk) - chunk.rfind("\n") - 1
        else:
            self.col += len(chunk)
        self.mark = self.pos

    def available(self, n: int) -> bool:
        """Whether n characters are buffered, reading from the stream as needed."""
        while len(self.buffer) - self.pos < n:
            if not self.more():
                return False
        return True

    def read_char(self) -> str | None:
        self.refresh()
        if self.pos >= len(self.buffer) and not self.available(1):
            return None
        ch = self.buffer[self.pos]
        self.pos += 1
        return ch

    def peek_char(self) -> str | None:
        self.refresh()
        if self.pos >= len(self.buffer) and not self.available(1):
            return None
        return self.buffer[self.pos]

    def read_line(self) -> str | None:
        self.refresh()
        while self.buffer.find("\n", self.pos) < 0 and self.more():
            pass
        if self.pos >= len(self.buffer):
            return None
        end = self.buffer.find("\n", self.pos)
        if end < 0:
            end = len(self.buffer)
        line = self.buffer[self.pos : end]
        self.pos = min(end + 1, len(self.buffer))
        return line.removesuffix("\r")

    def read_string(self, k: int) -> str | None:
        self.refresh()
        self.available(k)
        if k > 0 and self.pos >= len(self.buffer):
            return None
        text = self.buffer[self.pos : self.pos + k]
        self.pos += len(text)
        return text


class OutputPort(Port):
    """A port written to: textual or binary."""

    is_output = True
    what = "an output port"

    def flush(self) -> None:
        """Pass what was written on to the file or stream (if there is one)."""


class TextOutputPort(OutputPort):
    """Characters into a string (`target` None) or a text stream."""

    what = "a textual output port"

    def __init__(
        self,
        name: str = "string",
        target: Callable[[], IO[str]] | None = None,
        owned: IO[str] | None = None,
    ) -> None:
        super().__init__(name)
        self.chunks: list[str] = []
        self._target = target
        self._owned = owned  # a file this port opened, and so closes

    def write(self, text: str) -> None:
        if self._target is None:
            self.chunks.append(text)
        else:
            self._target().write(text)

    def getvalue(self) -> str:
        text = "".join(self.chunks)
        self.chunks = [text]
        return text

    def flush(self) -> None:
        if self._target is not None:
            self._target().flush()

    def close(self) -> None:
        if self.is_open and self._owned is not None:
            self._owned.close()
        super().close()


class BinaryInputPort(Port):
    """Bytes from a bytevector or a file's contents."""

    is_input = True
    textual = False
    what = "a binary input port"

    def __init__(self, data: bytes | bytearray, name: str = "bytevector") -> None:
        super().__init__(name)
        self.data = bytes(data)
        self.pos = 0

    def read(self, k: int) -> bytes:
        piece = self.data[self.pos : self.pos + k]
        self.pos += len(piece)
        return piece


class BinaryOutputPort(OutputPort):
    """Bytes into a bytevector (`owned` None) or a binary file."""

    textual = False
    what = "a binary output port"

    def __init__(self, name: str = "bytevector", owned: IO[bytes] | None = None) -> None:
        super().__init__(name)
        self.data = bytearray()
        self._owned = owned

    def write(self, data: bytes) -> None:
        if self._owned is None:
            self.data += data
        else:
            self._owned.write(data)

    def flush(self) -> None:
        if self._owned is not None:
            self._owned.flush()

    def close(self) -> None:
        if self.is_open and self._owned is not None:
            self._owned.close()
        super().close()


# --- the current ports ------------------------------------------------------------------

console_input = TextInputPort(name="console", stream=lambda: sys.stdin, source="<stdin>")
console_output = TextOutputPort(name="console", target=lambda: sys.stdout)
console_error = TextOutputPort(name="console-error", target=lambda: sys.stderr)

current_input_port = Parameter(console_input, name="current-input-port")
current_output_port = Parameter(console_output, name="current-output-port")
current_error_port = Parameter(console_error, name="current-error-port")

# A Parameter is itself the procedure (calling it reads it), and its __slots__ leave
# no room for the attributes @primitive sets, so it goes into the registry directly.
PRIMITIVES["current-input-port"] = current_input_port
PRIMITIVES["current-output-port"] = current_output_port
PRIMITIVES["current-error-port"] = current_error_port


P = TypeVar("P", bound=Port)


def port_arg(
    proc: str, port: object, default: Parameter, kind: type[P], position: int | None = None
) -> P:
    """The port argument, or the current port `default` holds when it is None: a `kind`
    of port, and open."""
    if port is None:
        port = default()
    if not isinstance(port, kind):
        raise wrong_type(proc, kind.what, port, position)
    if not port.is_open:
        raise fail(f"{proc}: the port is closed", port)
    return port


# --- predicates -------------------------------------------------------------------------


@primitive("port?", 1)
def is_port(x: object) -> bool:
    return isinstance(x, Port)


@primitive("input-port?", 1)
def is_input_port(x: object) -> bool:
    return isinstance(x, Port) and x.is_input


@primitive("output-port?", 1)
def is_output_port(x: object) -> bool:
    return isinstance(x, Port) and x.is_output


@primitive("textual-port?", 1)
def is_textual_port(x: object) -> bool:
    return isinstance(x, Port) and x.textual


@primitive("binary-port?", 1)
def is_binary_port(x: object) -> bool:
    return isinstance(x, Port) and not x.textual


def _port(proc: str, x: object) -> Port:
    if not isinstance(x, Port):
        raise wrong_type(proc, "a port", x)
    return x


@primitive("input-port-open?", 1)
def is_input_port_open(x: object) -> bool:
    port = _port("input-port-open?", x)
    return port.is_input and port.is_open


@primitive("output-port-open?", 1)
def is_output_port_open(x: object) -> bool:
    port = _port("output-port-open?", x)
    return port.is_output and port.is_open


# --- closing ----------------------------------------------------------------------------


@primitive("close-port", 1)
def close_port(x: object) -> object:
    _port("close-port", x).close()
    return UNSPECIFIED


@primitive("close-input-port", 1)
def close_input_port(x: object) -> object:
    if not isinstance(x, Port) or not x.is_input:
        raise wrong_type("close-input-port", "an input port", x)
    x.close()
    return UNSPECIFIED


@primitive("close-output-port", 1)
def close_output_port(x: object) -> object:
    if not isinstance(x, OutputPort):
        raise wrong_type("close-output-port", OutputPort.what, x)
    x.close()
    return UNSPECIFIED


# --- string and bytevector ports --------------------------------------------------------


@primitive("open-input-string", 1)
def open_input_string(s: object) -> TextInputPort:
    return TextInputPort(string_arg("open-input-string", s).s)


@primitive("open-output-string", 0)
def open_output_string() -> TextOutputPort:
    return TextOutputPort()


@primitive("get-output-string", 1)
def get_output_string(port: object) -> MString:
    if type(port) is not TextOutputPort or port._target is not None:
        raise wrong_type("get-output-string", "a string output port", port)
    return MString(port.getvalue())


@primitive("open-input-bytevector", 1)
def open_input_bytevector(bytevector: object) -> BinaryInputPort:
    return BinaryInputPort(bytevector_arg("open-input-bytevector", bytevector, None))


@primitive("open-output-bytevector", 0)
def open_output_bytevector() -> BinaryOutputPort:
    return BinaryOutputPort()


@primitive("get-output-bytevector", 1)
def get_output_bytevector(port: object) -> bytearray:
    if type(port) is not BinaryOutputPort or port._owned is not None:
        raise wrong_type("get-output-bytevector", "a bytevector output port", port)
    return bytearray(port.data)


# --- procedures that use a port for the extent of a call ---------------------------------


@primitive("call-with-port", 2)
def call_with_port(port: object, proc: object) -> object:
    from grl.scheme.calls import call

    p = _port("call-with-port", port)
    result = call(proc, p)
    p.close()  # only when proc returns: R7RS leaves the port open on an escape
    return result


@primitive("eof-object", 0)
def eof_object() -> object:
    return EOF


@primitive("eof-object?", 1)
def is_eof_object(x: object) -> bool:
    return x is EOF
