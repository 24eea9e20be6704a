"""The spelling of strings, characters and symbols, both ways.

The reader decodes escapes with these tables and the printer encodes with them, so
what `write` produces is always what `read` accepts.
"""

from __future__ import annotations

import re

from grl.reader.numbers import parse_number

# R7RS character names (section 6.6).
CHAR_NAMES = {
    "alarm": "\x07",
    "backspace": "\x08",
    "delete": "\x7f",
    "escape": "\x1b",
    "newline": "\n",
    "null": "\x00",
    "return": "\r",
    "space": " ",
    "tab": "\t",
}
# The names the printer uses. DEL is written #\x7f, like every other character that
# has no printable glyph and no name here.
WRITTEN_CHAR_NAMES = {ch: name for name, ch in CHAR_NAMES.items() if name != "delete"}

# Mnemonic escapes inside "strings" and |symbols| (section 7.1.1).
_MNEMONIC = {"a": "\x07", "b": "\x08", "t": "\t", "n": "\n", "r": "\r"}
_WRITTEN_MNEMONIC = {ch: f"\\{c}" for c, ch in _MNEMONIC.items()}

_STRING_ESCAPE = re.compile(r"\\(?:x([0-9a-fA-F]+);|[ \t]*(?:\r\n|\n|\r)[ \t]*|(.?))", re.S)


class EscapeError(Exception):
    """A bad escape at `offset` within the decoded text (the reader locates it)."""

    def __init__(self, offset: int, message: str) -> None:
        super().__init__(message)
        self.offset = offset
        self.message = message


def scalar(code: int, offset: int, spelling: str) -> str:
    """The character with code point `code`, if it is a Unicode scalar value."""
    if code > 0x10FFFF or 0xD800 <= code <= 0xDFFF:
        raise EscapeError(offset, f"{spelling} is not a Unicode scalar value")
    return chr(code)


def decode_escapes(body: str, closer: str) -> str:
    """The characters of a string or |symbol| body, escapes decoded.

    `closer` is `"` for strings and `|` for symbols. Strings also allow line
    continuations (backslash, spaces, newline, spaces: all removed).

    Raises:
        EscapeError: for an unknown escape or a bad hex escape.
    """

    def replace(m: re.Match[str]) -> str:
        hex_digits, other = m.group(1), m.group(2)
        if hex_digits is not None:
            return scalar(int(hex_digits, 16), m.start(), f"\\x{hex_digits};")
        if other is None:  # a line continuation
            if closer == '"':
                return ""
            raise EscapeError(m.start(), "line continuations are only allowed in strings")
        if other in _MNEMONIC:
            return _MNEMONIC[other]
        if other in ('"', "\\", "|"):
            return other
        if other == "x":
            raise EscapeError(m.start(), "a hex escape needs hex digits and a ';', as in \\x41;")
        kind = "string" if closer == '"' else "|symbol|"
        return _bad_escape(m.start(), other, kind)

    return _STRING_ESCAPE.sub(replace, body)


def _bad_escape(offset: int, other: str, kind: str) -> str:
    shown = repr(other)[1:-1] if other else ""
    raise EscapeError(offset, f"unknown escape '\\{shown}' in {kind} (use \\\\ for a backslash)")


def _escape_char(ch: str, closer: str) -> str:
    if ch == closer:
        return "\\" + ch
    if ch == "\\":
        # R7RS lists no \\ escape in |symbols|, but other Schemes write |\\123| and
        # the reader accepts it in both
        return "\\\\"
    mnemonic = _WRITTEN_MNEMONIC.get(ch)
    if mnemonic is not None:
        return mnemonic
    if ch.isprintable():
        return ch
    return f"\\x{ord(ch):x};"


def shown(text: str, limit: int = 40) -> str:
    """`text` as an error message shows it: on one line, unprintables escaped."""
    if len(text) > limit:
        text = text[: limit - 3] + "..."
    if text.isprintable():
        return text
    return "".join(ch if ch.isprintable() else f"\\x{ord(ch):x};" for ch in text)


def string_literal(s: str) -> str:
    """`s` written as a Scheme string literal, with quotes."""
    if s.isprintable() and '"' not in s and "\\" not in s:
        return f'"{s}"'
    return '"' + "".join(_escape_char(ch, '"') for ch in s) + '"'


def char_literal(ch: str) -> str:
    """The character `ch` written as `#\\a`, `#\\space` or `#\\x7f`."""
    name = WRITTEN_CHAR_NAMES.get(ch)
    if name is not None:
        return "#\\" + name
    if ch.isprintable():
        return "#\\" + ch
    return f"#\\x{ord(ch):x}"


_INITIAL = r"a-zA-Z!$%&*/:<=>?^_~\x80-\U0010ffff"
_SUBSEQUENT = _INITIAL + r"0-9+\-.@"
_SIGN_SUBSEQUENT = _INITIAL + r"+\-@"
_BARE_IDENTIFIER = re.compile(
    rf"[{_INITIAL}][{_SUBSEQUENT}]*"
    rf"|[+-](?:[{_SIGN_SUBSEQUENT}][{_SUBSEQUENT}]*)?"
    rf"|[+-]?\.[{_SIGN_SUBSEQUENT}.][{_SUBSEQUENT}]*"
)


_INFNAN_START = re.compile(r"[+-](?:inf|nan)\.0", re.IGNORECASE)


def is_bare_identifier(name: str) -> bool:
    """Whether `name` can be written without |bars| and read back as itself.

    It must be an R7RS identifier (non-ASCII characters count as letters if they
    are printable) and must not spell a number, as `+inf.0`, `+i` and `-i` do.
    Names that start like `+inf.0` or `+nan.0` (`+nan.0abc`) are barred too: R7RS
    reads them as identifiers, but a reader that takes the longest number prefix
    would not, and bars cost nothing.
    """
    if _BARE_IDENTIFIER.fullmatch(name) is None:
        return False
    if not name.isascii() and not name.isprintable():
        return False
    if name[0] not in "+-.":
        return True
    return parse_number(name) is None and _INFNAN_START.match(name) is None


def pipe_literal(name: str) -> str:
    """A symbol name written between |bars|, with escapes."""
    return "|" + "".join(_escape_char(ch, "|") for ch in name) + "|"


def symbol_literal(name: str) -> str:
    """A symbol as `write` spells it: bare when possible, else |piped|."""
    return name if is_bare_identifier(name) else pipe_literal(name)
