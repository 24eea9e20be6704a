"""Scheme data to text: `write`, `write-shared`, `write-simple` and `display`.

Choices (R7RS leaves them open):

- `(quote x)` is written as `(quote x)`, not `'x`; the same for quasiquote,
  unquote and unquote-splicing. The text is longer but never ambiguous.
- Symbols are written bare when they are R7RS identifiers that do not spell a
  number, otherwise between bars: `|two words|`, `|1+|`, `||`.
- Characters with an R7RS name are written by name (`#\\space`, `#\\newline`),
  except DEL, which is `#\\x7f` like every other unprintable character.
- `write` and `display` label only the pairs and vectors that close a cycle, so
  they terminate: `#0=(a b . #0#)`. `write_shared_string` labels everything that
  occurs twice. `write_simple_string` uses no labels and does not terminate on
  circular data, as R7RS allows.
- Non-data: an object's `scheme_repr()` if it has one; `#<procedure NAME>` for
  callables with a `scheme_name`, `#<procedure>` for other callables;
  `#<unspecified>`, `#<eof>`; numpy arrays as vectors and numpy scalars as the
  Python value they hold; anything else as `#<python TYPE>`.

Printing is iterative (an explicit stack), so neither a 100000-element list nor a
10000-deep nesting reaches Python's recursion limit.
"""

from __future__ import annotations

from fractions import Fraction

from grl.reader.datum import EOF, NIL, UNSPECIFIED, Char, MString, Pair, Symbol
from grl.reader.exact_complex import ExactComplex
from grl.reader.lexemes import char_literal, string_literal, symbol_literal
from grl.reader.numbers import format_number

_PRINT, _EMIT, _TAIL = 0, 1, 2  # kinds of work on the printer's stack


def write_string(obj: object) -> str:
    """`obj` as R7RS `write` prints it: readable, with labels only for cycles."""
    return _Printer(_labels(obj, shared=False), display=False).run(obj)


def write_shared_string(obj: object) -> str:
    """`obj` as `write-shared` prints it: labels for every pair or vector seen twice."""
    return _Printer(_labels(obj, shared=True), display=False).run(obj)


def write_simple_string(obj: object) -> str:
    """`obj` as `write-simple` prints it: no labels (loops forever on a cycle)."""
    return _Printer({}, display=False).run(obj)


def display_string(obj: object) -> str:
    """`obj` as `display` prints it: strings and characters as their raw text."""
    return _Printer(_labels(obj, shared=False), display=True).run(obj)


def _is_numpy(x: object) -> bool:
    # Detect numpy without importing it: importing numpy costs more than printing.
    return type(x).__module__ == "numpy"


def _labels(root: object, shared: bool) -> dict[int, object]:
    """The pairs and vectors that need a datum label, by id.

    A depth-first walk in printing order (car before cdr). Every cycle contains
    a back edge of such a walk, so labelling the back edges' targets is enough to
    make printing terminate; with `shared`, every object reached twice is labelled.
    """
    t = type(root)
    if t is not Pair and t is not list:
        return {}
    state: dict[int, bool] = {}  # id -> still on the current path
    labels: dict[int, object] = {}
    stack: list[tuple[bool, object]] = [(False, root)]
    while stack:
        leaving, x = stack.pop()
        if leaving:
            state[id(x)] = False
            continue
        t = type(x)
        if t is not Pair and t is not list:
            continue
        on_path = state.get(id(x))
        if on_path is not None:
            if on_path or shared:
                labels[id(x)] = x
            continue
        state[id(x)] = True
        stack.append((True, x))
        if t is Pair:
            stack.append((False, x.cdr))  # type: ignore[attr-defined]
            stack.append((False, x.car))  # type: ignore[attr-defined]
        else:
            stack.extend((False, item) for item in reversed(x))  # type: ignore[call-overload]
    return labels


class _Printer:
    def __init__(self, labels: dict[int, object], display: bool) -> None:
        self.labels = labels
        self.numbers: dict[int, int] = {}  # id -> label number, once printed
        self.display = display

    def run(self, obj: object) -> str:
        out: list[str] = []
        stack: list[tuple[int, object]] = [(_PRINT, obj)]
        while stack:
            kind, x = stack.pop()
            if kind == _EMIT:
                out.append(x)  # type: ignore[arg-type]
            elif kind == _TAIL:
                self._tail(x, out, stack)
            else:
                self._print(x, out, stack)
        return "".join(out)

    def _label(self, x: object, out: list[str]) -> bool:
        """Emit `#n=` or `#n#` for a labelled object; True if it is already printed."""
        key = id(x)
        if key not in self.labels:
            return False
        n = self.numbers.get(key)
        if n is not None:
            out.append(f"#{n}#")
            return True
        n = self.numbers[key] = len(self.numbers)
        out.append(f"#{n}=")
        return False

    def _print(self, x: object, out: list[str], stack: list[tuple[int, object]]) -> None:
        t = type(x)
        if t is Pair:
            if self._label(x, out):
                return
            out.append("(")
            stack.append((_TAIL, x.cdr))  # type: ignore[attr-defined]
            stack.append((_PRINT, x.car))  # type: ignore[attr-defined]
        elif t is list:
            if self._label(x, out):
                return
            self._sequence("#(", x, stack)  # type: ignore[arg-type]
        else:
            out.append(self._atom(x))

    def _sequence(self, opener: str, items: list[object], stack: list[tuple[int, object]]) -> None:
        stack.append((_EMIT, ")"))
        for i in range(len(items) - 1, -1, -1):
            stack.append((_PRINT, items[i]))
            if i:
                stack.append((_EMIT, " "))
        stack.append((_EMIT, opener))

    def _tail(self, rest: object, out: list[str], stack: list[tuple[int, object]]) -> None:
        """Continue a list after an element: `rest` is the cdr just reached."""
        if rest is NIL:
            out.append(")")
        elif type(rest) is Pair and id(rest) not in self.labels:
            out.append(" ")
            stack.append((_TAIL, rest.cdr))
            stack.append((_PRINT, rest.car))
        else:
            out.append(" . ")
            stack.append((_EMIT, ")"))
            stack.append((_PRINT, rest))

    def _atom(self, x: object) -> str:
        if x is True:
            return "#t"
        if x is False:
            return "#f"
        t = type(x)
        if t is int or t is float or t is Fraction:
            return format_number(x)  # type: ignore[arg-type]
        if t is Symbol:
            return x.name if self.display else symbol_literal(x.name)  # type: ignore[attr-defined]
        if t is MString:
            return x.s if self.display else string_literal(x.s)  # type: ignore[attr-defined]
        if t is Char:
            return x.ch if self.display else char_literal(x.ch)  # type: ignore[attr-defined]
        if x is NIL:
            return "()"
        return self._other(x)

    def _other(self, x: object) -> str:
        if isinstance(x, (bytearray, bytes)):
            return "#u8(" + " ".join(str(b) for b in x) + ")"
        if x is UNSPECIFIED:
            return "#<unspecified>"
        if x is EOF:
            return "#<eof>"
        if _is_numpy(x) and hasattr(x, "tolist"):
            value = x.tolist()  # arrays become nested lists: vectors; scalars: Python's
            return _Printer(_labels(value, False), self.display).run(value)
        scheme_repr = getattr(x, "scheme_repr", None)
        if scheme_repr is not None and callable(scheme_repr):
            return str(scheme_repr())
        if isinstance(x, bool):
            return "#t" if x else "#f"
        if isinstance(x, (int, float, Fraction, complex, ExactComplex)):
            return format_number(x)  # complex numbers; int subclasses, e.g. IntEnum
        if isinstance(x, str):
            return x if self.display else string_literal(x)
        if callable(x):
            name = getattr(x, "scheme_name", None)
            return f"#<procedure {name}>" if name is not None else "#<procedure>"
        return f"#<python {type(x).__name__}>"
