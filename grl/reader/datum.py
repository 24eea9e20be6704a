"""The Scheme data model.

| Scheme          | Python                                   |
|-----------------|------------------------------------------|
| boolean         | `True` / `False` (never confused with 0/1: see `is_true`, `eqv`) |
| exact integer   | `int` (not `bool`)                       |
| exact rational  | `fractions.Fraction` (denominator > 1)   |
| inexact real    | `float`                                  |
| exact complex   | `ExactComplex` (rational parts, imaginary part never 0) |
| inexact complex | `complex`                                |
| symbol          | `Symbol`, interned: compare with `is`    |
| empty list      | `NIL`, the one `EmptyList`               |
| pair            | `Pair` (mutable `car`/`cdr`, optional source spans) |
| character       | `Char`                                   |
| string          | `MString` (mutable, for `string-set!`)   |
| vector          | `list`                                   |
| bytevector      | `bytearray`                              |

Only `False` is false in Scheme; everything else, `NIL` and `0` included, is true.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from fractions import Fraction

from grl.reader.exact_complex import ExactComplex
from grl.source import Span


class Symbol:
    """An interned symbol. `Symbol.intern(name)` (or `sym`) gives the one per name."""

    __slots__ = ("name", "__weakref__")
    _table: dict[str, Symbol] = {}

    def __init__(self, name: str) -> None:
        self.name = name

    @classmethod
    def intern(cls, name: str) -> Symbol:
        s = cls._table.get(name)
        if s is None:
            s = cls._table[name] = cls(name)
        return s

    @property
    def interned(self) -> bool:
        return Symbol._table.get(self.name) is self

    def __repr__(self) -> str:
        return f"Symbol({self.name!r})"

    # Identity equality and hashing (object defaults) are what we want.


def sym(name: str) -> Symbol:
    """The interned symbol called `name`."""
    return Symbol.intern(name)


class EmptyList:
    """The empty list `()`. There is one, `NIL`. It is true, as in Scheme."""

    __slots__ = ()
    _instance: EmptyList | None = None

    def __new__(cls) -> EmptyList:
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "NIL"

    def __iter__(self) -> Iterator[object]:
        return iter(())

    def __len__(self) -> int:
        return 0


NIL = EmptyList()


class Pair:
    """A mutable cons cell.

    `span` is where the list (or dotted tail) starting at this pair was read from;
    `car_span` is where its `car` was read from, which is how an atom read from
    source (a symbol, a number) reports its position. Both are None for pairs made
    at run time.
    """

    __slots__ = ("car", "cdr", "span", "car_span")

    def __init__(
        self, car: object, cdr: object, span: Span | None = None, car_span: Span | None = None
    ) -> None:
        self.car = car
        self.cdr = cdr
        self.span = span
        self.car_span = car_span

    def __iter__(self) -> Iterator[object]:
        """Iterate over the elements of a proper list; stops at a dotted tail."""
        p: object = self
        while type(p) is Pair:
            yield p.car
            p = p.cdr

    def __repr__(self) -> str:
        from grl.reader.printer import write_string

        return write_string(self)

    # Pairs compare by identity (eq?); `equal` below is Scheme's equal?.


class Char:
    """A Scheme character. Equal (and eqv?) when the code points are equal."""

    __slots__ = ("ch",)

    def __init__(self, ch: str) -> None:
        self.ch = ch

    def __eq__(self, other: object) -> bool:
        return type(other) is Char and other.ch == self.ch

    def __hash__(self) -> int:
        return hash(("char", self.ch))

    def __repr__(self) -> str:
        return f"Char({self.ch!r})"


class MString:
    """A mutable Scheme string. Identity is `eq?`; `equal` compares contents."""

    __slots__ = ("s",)

    def __init__(self, s: str = "") -> None:
        self.s = s

    def __repr__(self) -> str:
        return f"MString({self.s!r})"

    def __str__(self) -> str:
        return self.s


class Unspecified:
    """The value of expressions whose value R7RS leaves unspecified."""

    __slots__ = ()
    _instance: Unspecified | None = None

    def __new__(cls) -> Unspecified:
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "UNSPECIFIED"


UNSPECIFIED = Unspecified()


class EofObject:
    """The end-of-file object returned by `read`, `read-char` etc."""

    __slots__ = ()
    _instance: EofObject | None = None

    def __new__(cls) -> EofObject:
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "EOF"


EOF = EofObject()


# --- helpers on data -------------------------------------------------------------


def is_true(x: object) -> bool:
    """Scheme truth: everything but #f."""
    return x is not False


def is_number(x: object) -> bool:
    t = type(x)
    return t is int or t is float or t is Fraction or t is complex or t is ExactComplex


def make_list(items: Iterable[object], tail: object = NIL) -> object:
    """A Scheme list of `items`, ending in `tail` (NIL for a proper list)."""
    result = tail
    for x in reversed(list(items)):
        result = Pair(x, result)
    return result


def list_to_python(x: object) -> list[object] | None:
    """The elements of a proper list, or None if `x` is not a proper list."""
    out: list[object] = []
    seen = 0
    slow = x
    while type(x) is Pair:
        out.append(x.car)
        x = x.cdr
        seen += 1
        if seen % 2 == 0:  # Floyd: a circular list is not a proper list
            slow = slow.cdr  # type: ignore[attr-defined]  # behind x: a Pair
            if slow is x and type(x) is Pair:
                return None
    return out if x is NIL else None


def eqv(a: object, b: object) -> bool:
    """Scheme `eqv?`: 2 and 2.0 differ, #t and 1 differ, chars and numbers by value."""
    if a is b:
        return True
    ta = type(a)
    if ta is not type(b):
        return False
    if ta is int or ta is Fraction or ta is Char or ta is ExactComplex:
        return a == b
    if ta is float:
        return _eqv_float(a, b)  # type: ignore[arg-type]
    if ta is complex:
        return _eqv_float(a.real, b.real) and _eqv_float(a.imag, b.imag)  # type: ignore[attr-defined]
    return False


def _eqv_float(a: float, b: float) -> bool:
    # eqv? 0.0 -0.0 is #f; +nan.0 is eqv? to itself
    return (a == b and str(a) == str(b)) or (a != a and b != b)


_EQUAL_BUDGET = 1000
"""Pairs and vectors `equal` compares before it starts watching for cycles."""


def equal(a: object, b: object) -> bool:
    """Scheme `equal?`: recurses into pairs, vectors, strings and bytevectors.

    It terminates on circular structures (R7RS 6.1): two structures are equal when
    their infinite unfoldings are. After the first `_EQUAL_BUDGET` pairs and vectors,
    every pair of nodes compared is merged into one class (union-find, as in Adams
    and Dybvig's algorithm); a pair already in one class is taken as equal, which is
    sound because a mismatch anywhere ends the comparison with #f. Iterative: deep
    nesting costs no Python stack.
    """
    todo: list[tuple[object, object]] = []
    budget = _EQUAL_BUDGET
    classes: dict[int, object] | None = None  # id -> a node of the same class
    while True:
        if not eqv(a, b):
            ta = type(a)
            if ta is not type(b):
                return False
            if ta is Pair or ta is list:
                seen = False
                if budget:
                    budget -= 1
                else:
                    if classes is None:
                        classes = {}
                    ra, rb = _find(classes, a), _find(classes, b)
                    seen = ra is rb  # already taken as equal: nothing to compare
                    if not seen:
                        classes[id(ra)] = rb
                if seen:
                    pass
                elif ta is Pair:
                    todo.append((a.cdr, b.cdr))  # type: ignore[attr-defined]
                    a, b = a.car, b.car  # type: ignore[attr-defined]
                    continue
                else:
                    if len(a) != len(b):  # type: ignore[arg-type]
                        return False
                    todo.extend(zip(reversed(a), reversed(b)))  # type: ignore[call-overload]
            elif ta is MString:
                if a.s != b.s:  # type: ignore[attr-defined]
                    return False
            elif ta is bytearray:
                if a != b:
                    return False
            else:
                return False
        if not todo:
            return True
        a, b = todo.pop()


def _find(classes: dict[int, object], x: object) -> object:
    """The representative of `x`'s class, compressing the path to it."""
    root = x
    while id(root) in classes:
        root = classes[id(root)]
    while x is not root:
        parent = classes[id(x)]
        classes[id(x)] = root
        x = parent
    return root
