"""The callbacks that turn the parse into Scheme data, with source spans.

`DatumBuilder` is the Lark transformer of grammar.lark: its upper-case methods are
called when a terminal is shifted, its lower-case methods when a rule is reduced,
both in source order. No parse tree is kept. While parsing, a datum travels as a
pair `(value, span)`; lists turn these into `Pair`s.

Span convention (see grl.source): 1-based lines and columns, end exclusive. Spans
are made only by `make_span`, and given to pairs only by `_chain`: every pair of a
list read from source gets `span` (from its element to the closing paren; the
first pair's span is the whole list, parens included) and `car_span` (where its
element was read from), which is how atoms report their positions.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any

from grl.errors import GrlSyntaxError
from grl.reader.datum import NIL, Char, MString, Pair, sym
from grl.reader.lexemes import CHAR_NAMES, EscapeError, decode_escapes, scalar, shown
from grl.reader.lexer import Lexeme
from grl.reader.numbers import parse_number
from grl.source import Span

Children = list[Any]
"""What a rule's callback is given: its children's values (the methods named `list` and
`vector` below shadow the builtin inside the class)."""

Located = tuple[Any, Span]

_ABBREVIATIONS = {
    "'": sym("quote"),
    "`": sym("quasiquote"),
    ",": sym("unquote"),
    ",@": sym("unquote-splicing"),
}
_BOOLEANS = {"#t": True, "#true": True, "#f": False, "#false": False}
_NUMERIC_START = frozenset("0123456789+-.")
_DIGITS = frozenset("0123456789")
_HEX = frozenset("0123456789abcdefABCDEF")
# Interned symbols by name, without sym()'s two calls: most atoms are symbols.
_SYMBOLS: dict[str, object] = {}
_ZERO_DENOMINATOR = re.compile(r"[+-]?[0-9]+/0+", re.ASCII)


def _span_maker() -> Callable[[str, int, int, int, int], Span]:
    """The fastest way to make a Span, which the reader does twice per list element.

    Span is a frozen dataclass, whose generated __init__ assigns each field through
    object.__setattr__; setting the slots through their descriptors makes the same
    object a third faster, and reading a large file about 8% faster. If Span ever
    stops being exactly these five slots, the plain constructor is used.
    """
    names = ("source", "line", "col", "end_line", "end_col")
    if getattr(Span, "__slots__", None) != names or Span.__init__.__code__.co_argcount != 6:
        return Span
    new = Span.__new__
    set_source, set_line, set_col, set_end_line, set_end_col = (
        Span.__dict__[name].__set__ for name in names
    )

    def make_span(source: str, line: int, col: int, end_line: int, end_col: int) -> Span:
        s = new(Span)
        set_source(s, source)
        set_line(s, line)
        set_col(s, col)
        set_end_line(s, end_line)
        set_end_col(s, end_col)
        return s

    return make_span


make_span = _span_maker()


class Placeholder:
    """A `#n#` read before its `#n=` datum is complete (a reference into a cycle)."""

    __slots__ = ("label", "span", "resolved")

    def __init__(self, label: int, span: Span) -> None:
        self.label = label
        self.span = span
        self.resolved = False


def _looks_numeric(text: str) -> bool:
    """Whether R7RS forbids `text` as an identifier because it starts like a number."""
    if text[0] in _DIGITS:
        return True
    rest = text[1:] if text[0] in "+-" else text
    if rest[:1] == ".":
        rest = rest[1:]
    return rest[:1] in _DIGITS


class DatumBuilder:
    """Lark callbacks that build data from grammar.lark's terminals and rules."""

    def __init__(self) -> None:
        self.reset("<string>")

    def reset(self, source: str) -> None:
        """Start reading a new text called `source`."""
        self.source = source
        self.fold_case = False
        self.labels: dict[int, object] = {}
        self.pending: dict[int, list[Placeholder]] = {}

    def finish(self) -> None:
        """Check what only the end of the text can tell: every `#n#` was defined."""
        for placeholders in self.pending.values():
            for p in placeholders:
                raise GrlSyntaxError(f"datum label #{p.label}# is never defined", p.span)

    # --- spans -------------------------------------------------------------

    def _span(self, line: int, col: int, end_line: int, end_col: int) -> Span:
        return make_span(self.source, line, col, end_line, end_col)

    def _token_span(self, tok: Lexeme) -> Span:
        return make_span(self.source, tok.line, tok.column, tok.end_line, tok.end_column)

    def _chain(self, items: list[Located], tail: object, whole: Span) -> Pair:
        """The list of `items` ending in `tail`, read from `whole`.

        The first pair's span is `whole`; every other pair's runs from its element
        to the end of `whole`.
        """
        source, end_line, end_col = self.source, whole.end_line, whole.end_col
        p = tail
        for i in range(len(items) - 1, 0, -1):
            value, s = items[i]
            p = Pair(value, p, make_span(source, s.line, s.col, end_line, end_col), s)
        value, s = items[0]
        return Pair(value, p, whole, s)

    def _error_in_token(self, tok: Lexeme, offset: int, message: str) -> GrlSyntaxError:
        """A syntax error at character `offset` of the token `tok`."""
        text = tok.value
        newlines = text.count("\n", 0, offset)
        if newlines:
            line = tok.line + newlines
            col = offset - text.rindex("\n", 0, offset)
        else:
            line, col = tok.line, tok.column + offset
        return GrlSyntaxError(message, self._span(line, col, line, col + 2))

    # --- terminals ---------------------------------------------------------

    def ATOM(self, tok: Lexeme) -> Located:
        # The most frequent callback: spans made in line, not through _token_span.
        text = tok.value
        span = make_span(self.source, tok.line, tok.column, tok.end_line, tok.end_column)
        if text[0] in _NUMERIC_START:
            n = parse_number(text)
            if n is not None:
                return n, span
            if _looks_numeric(text):
                raise GrlSyntaxError(self._bad_number(text), span)
        if self.fold_case:
            text = text.casefold()
        symbol = _SYMBOLS.get(text)
        if symbol is None:
            symbol = _SYMBOLS[text] = sym(text)
        return symbol, span

    @staticmethod
    def _bad_number(text: str) -> str:
        if _ZERO_DENOMINATOR.fullmatch(text):
            return f"division by zero in {text}"
        return f"bad number {shown(text)} (an identifier cannot start like a number)"

    def HASH_LITERAL(self, tok: Lexeme) -> Located:
        text = tok.value
        value: object = _BOOLEANS.get(text.lower())
        if value is None:
            value = parse_number(text)
            if value is None:
                raise GrlSyntaxError(
                    f"bad syntax {shown(text)}: not a boolean (#t #f #true #false) or a number",
                    self._token_span(tok),
                )
        return value, self._token_span(tok)

    def STRING(self, tok: Lexeme) -> Located:
        body = tok.value[1:-1]
        if "\\" in body:
            try:
                body = decode_escapes(body, '"')
            except EscapeError as e:
                raise self._error_in_token(tok, e.offset + 1, e.message) from None
        return MString(body), self._token_span(tok)

    def PIPE_SYMBOL(self, tok: Lexeme) -> Located:
        name = tok.value[1:-1]
        if "\\" in name:
            try:
                name = decode_escapes(name, "|")
            except EscapeError as e:
                raise self._error_in_token(tok, e.offset + 1, e.message) from None
        return sym(name), self._token_span(tok)

    def CHAR(self, tok: Lexeme) -> Located:
        name = tok.value[2:]
        if len(name) == 1:
            return Char(name), self._token_span(tok)
        key = name.casefold() if self.fold_case else name
        ch = CHAR_NAMES.get(key)
        if ch is None and key[0] == "x" and all(c in _HEX for c in key[1:]):
            try:
                ch = scalar(int(key[1:], 16), 0, f"#\\{name}")
            except EscapeError as e:
                raise GrlSyntaxError(e.message, self._token_span(tok)) from None
        if ch is None:
            raise GrlSyntaxError(
                f"bad character name #\\{shown(name)} (names are {', '.join(CHAR_NAMES)}; "
                f"or use #\\x41 for a code point)",
                self._token_span(tok),
            )
        return Char(ch), self._token_span(tok)

    def LABEL(self, tok: Lexeme) -> Lexeme:
        # `#n=` redefines n: references inside its datum must not see an older value.
        self.labels.pop(int(tok.value[1:-1]), None)
        return tok

    def LABEL_REF(self, tok: Lexeme) -> Located:
        n = int(tok.value[1:-1])
        span = self._token_span(tok)
        if n in self.labels:
            return self.labels[n], span
        p = Placeholder(n, span)
        self.pending.setdefault(n, []).append(p)
        return p, span

    def directive(self, tok: Lexeme) -> Lexeme:
        """Lexer callback for `#!fold-case` / `#!no-fold-case`."""
        name = tok.value[2:]
        if name == "fold-case":
            self.fold_case = True
        elif name == "no-fold-case":
            self.fold_case = False
        else:
            raise GrlSyntaxError(
                f"unknown directive #!{shown(name)} (known: #!fold-case, #!no-fold-case)",
                self._token_span(tok),
            )
        return tok

    # --- rules ---------------------------------------------------------------

    def start(self, c: Children) -> list[Located]:
        return c[0] if c else []

    def seq_first(self, c: Children) -> list[Located]:
        return [c[0]]

    def seq_empty(self, c: Children) -> list[Located]:
        return []

    def seq_more(self, c: Children) -> list[Located]:
        items: list[Located] = c[0]
        items.append(c[1])
        return items

    def seq_same(self, c: Children) -> list[Located]:
        items: list[Located] = c[0]
        return items

    def datum_comment(self, c: Children) -> None:
        return None

    def skip(self, c: Children) -> None:
        return None

    def list(self, c: Children) -> Located:
        # ( seq? )
        open_, close = c[0], c[-1]
        span = self._span(open_.line, open_.column, close.end_line, close.end_column)
        if len(c) == 2 or not c[1]:
            return NIL, span
        return self._chain(c[1], NIL, span), span

    def dotted_list(self, c: Children) -> Located:
        # ( seq . skip? datum skip? )
        open_, items, dot, close = c[0], c[1], c[2], c[-1]
        if not items:
            raise GrlSyntaxError(
                "'.' must come after at least one datum, as in (a . b)", self._token_span(dot)
            )
        tail = c[-2] if c[-2] is not None else c[-3]
        span = self._span(open_.line, open_.column, close.end_line, close.end_column)
        return self._chain(items, tail[0], span), span

    def vector(self, c: Children) -> Located:
        # #( seq? )
        open_, close = c[0], c[-1]
        items = c[1] if len(c) == 3 else []
        span = self._span(open_.line, open_.column, close.end_line, close.end_column)
        return [value for value, _ in items], span

    def bytevector(self, c: Children) -> Located:
        # #u8( seq? )
        open_, close = c[0], c[-1]
        items = c[1] if len(c) == 3 else []
        for value, s in items:
            if type(value) is not int or not 0 <= value <= 255:
                from grl.reader.printer import write_string

                raise GrlSyntaxError(
                    f"bytevector elements must be exact integers from 0 to 255, "
                    f"not {write_string(value)}",
                    s,
                )
        span = self._span(open_.line, open_.column, close.end_line, close.end_column)
        return bytearray(value for value, _ in items), span

    def abbreviation(self, c: Children) -> Located:
        # ' skip? datum  =>  (quote datum)
        tok, datum = c[0], c[-1]
        head = (_ABBREVIATIONS[tok.value], self._token_span(tok))
        whole = self._span(tok.line, tok.column, datum[1].end_line, datum[1].end_col)
        return self._chain([head, datum], NIL, whole), whole

    def labeled(self, c: Children) -> Located:
        # #n= skip? datum
        tok, (value, span) = c[0], c[-1]
        n = int(tok.value[1:-1])
        if type(value) is Placeholder and value.label == n:
            raise GrlSyntaxError(f"#{n}= cannot label itself", span)
        self._resolve(n, value)
        self.labels[n] = value
        return value, self._span(tok.line, tok.column, span.end_line, span.end_col)

    def _resolve(self, n: int, value: object) -> None:
        """Replace the placeholders of `#n#` inside `value` (the datum of `#n=`)."""
        pending = self.pending.pop(n, None)
        if not pending:
            return
        seen: set[int] = set()
        stack = [value]
        while stack:
            x = stack.pop()
            if id(x) in seen:
                continue
            seen.add(id(x))
            if type(x) is Pair:
                x.car = self._filled(x.car, n, value, stack)
                x.cdr = self._filled(x.cdr, n, value, stack)
            elif type(x) is list:
                for i, item in enumerate(x):
                    x[i] = self._filled(item, n, value, stack)
        for p in pending:
            if not p.resolved:
                raise GrlSyntaxError(f"datum label #{n}# is used before #{n}= defines it", p.span)

    @staticmethod
    def _filled(x: object, n: int, value: object, stack: Children) -> object:
        if type(x) is Placeholder and x.label == n:
            x.resolved = True
            return value
        if type(x) is Pair or type(x) is list:
            stack.append(x)
        return x
