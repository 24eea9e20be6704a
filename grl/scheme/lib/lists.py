"""R7RS pairs and lists (6.4), with the c[ad]r compositions of `(scheme cxr)`.

Every walk over a list is a loop (lists of a million elements are ordinary), and
every walk that could go round a circular list forever uses Floyd's two pointers.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

from grl.reader.datum import NIL, UNSPECIFIED, Pair, equal, eqv, is_true
from grl.scheme.lib.args import exact_nonneg, length_arg
from grl.scheme.primitives import fail, primitive, wrong_type

# --- pairs ------------------------------------------------------------------------------


@primitive("pair?", 1)
def is_pair(x: object) -> bool:
    return type(x) is Pair


@primitive("cons", 2)
def cons(a: object, b: object) -> Pair:
    return Pair(a, b)


@primitive("car", 1)
def car(x: object) -> object:
    if type(x) is Pair:
        return x.car
    raise wrong_type("car", "a pair", x)


@primitive("cdr", 1)
def cdr(x: object) -> object:
    if type(x) is Pair:
        return x.cdr
    raise wrong_type("cdr", "a pair", x)


@primitive("set-car!", 2)
def set_car(pair: object, x: object) -> object:
    if type(pair) is not Pair:
        raise wrong_type("set-car!", "a pair", pair, 1)
    pair.car = x
    return UNSPECIFIED


@primitive("set-cdr!", 2)
def set_cdr(pair: object, x: object) -> object:
    if type(pair) is not Pair:
        raise wrong_type("set-cdr!", "a pair", pair, 1)
    pair.cdr = x
    return UNSPECIFIED


def _cxr(name: str) -> Callable[[object], object]:
    steps = name[-2:0:-1]  # cadr takes the cdr first, then the car

    def cxr(x: object) -> object:
        v = x
        for step in steps:
            if type(v) is not Pair:
                raise wrong_type(name, "a pair", v)
            v = v.car if step == "a" else v.cdr
        return v

    cxr.__name__ = name.replace("-", "_")
    return primitive(name, 1)(cxr)


def _cxr_names() -> Iterator[str]:
    paths = ["a", "d"]
    for _ in range(3):
        paths = [p + s for p in paths for s in ("a", "d")]
        yield from (f"c{p}r" for p in paths)


for _name in _cxr_names():
    _cxr(_name)


# --- walking lists ----------------------------------------------------------------------


def _circular(proc: str, position: int | None) -> Exception:
    where = f" (argument {position})" if position is not None else ""
    return fail(f"{proc}: expected a proper list{where}, got a circular list")


def elements(proc: str, x: object, position: int | None = None) -> list[object]:
    """The elements of the proper list `x` as a Python list."""
    out = []
    slow: Any = x  # a pair fast has passed, once it moves (mypy cannot follow that)
    fast = x
    while type(fast) is Pair:
        out.append(fast.car)
        fast = fast.cdr
        if type(fast) is not Pair:
            break
        out.append(fast.car)
        fast = fast.cdr
        slow = slow.cdr
        if fast is slow:
            raise _circular(proc, position)
    if fast is not NIL:
        raise wrong_type(proc, "a proper list", x, position)
    return out


def pairs(proc: str, x: object, position: int | None = None) -> Iterator[Pair]:
    """The successive pairs of the proper list `x`, lazily (for searches)."""
    slow: Any = x  # a pair fast has passed, once it moves (mypy cannot follow that)
    fast = x
    moved = False
    while type(fast) is Pair:
        yield fast
        fast = fast.cdr
        if moved:
            slow = slow.cdr
            if fast is slow:
                raise _circular(proc, position)
        moved = not moved
    if fast is not NIL:
        raise wrong_type(proc, "a proper list", x, position)


# --- lists ------------------------------------------------------------------------------


@primitive("null?", 1)
def is_null(x: object) -> bool:
    return x is NIL


@primitive("list?", 1)
def is_list(x: object) -> bool:
    slow: Any = x  # a pair fast has passed, once it moves (mypy cannot follow that)
    fast = x
    while True:
        if fast is NIL:
            return True
        if type(fast) is not Pair:
            return False
        fast = fast.cdr
        if fast is NIL:
            return True
        if type(fast) is not Pair:
            return False
        fast = fast.cdr
        slow = slow.cdr
        if fast is slow:
            return False


@primitive("make-list", 1, 2)
def make_list_(k: object, fill: object = False) -> object:
    result: object = NIL
    for _ in range(length_arg("make-list", k, 1)):
        result = Pair(fill, result)
    return result


@primitive("list", 0, None)
def list_(*items: object) -> object:
    result: object = NIL
    for x in reversed(items):
        result = Pair(x, result)
    return result


@primitive("length", 1)
def length(x: object) -> int:
    return len(elements("length", x))


def _prepend(items: list[object], tail: object) -> object:
    for x in reversed(items):
        tail = Pair(x, tail)
    return tail


@primitive("append", 0, None)
def append(*args: object) -> object:
    """Copies every argument but the last, which is shared (and may be any object)."""
    if not args:
        return NIL
    result = args[-1]
    for i in range(len(args) - 2, -1, -1):
        result = _prepend(elements("append", args[i], i + 1), result)
    return result


@primitive("reverse", 1)
def reverse(x: object) -> object:
    result: object = NIL
    for item in elements("reverse", x):
        result = Pair(item, result)
    return result


def _tail(proc: str, x: object, k: object) -> tuple[object, int]:
    """The k-th cdr of `x`, and k."""
    n = exact_nonneg(proc, k, 2)
    p = x
    for i in range(n):
        if type(p) is not Pair:
            raise fail(f"{proc}: index {n} out of range for a list of length {i}")
        p = p.cdr
    return p, n


def _pair_at(proc: str, x: object, k: object) -> Pair:
    """The pair whose car is element k of `x` (for list-ref and list-set!)."""
    p, n = _tail(proc, x, k)
    if type(p) is not Pair:
        raise fail(f"{proc}: index {n} out of range for a list of length {n}")
    return p


@primitive("list-tail", 2)
def list_tail(x: object, k: object) -> object:
    return _tail("list-tail", x, k)[0]


@primitive("list-ref", 2)
def list_ref(x: object, k: object) -> object:
    return _pair_at("list-ref", x, k).car


@primitive("list-set!", 3)
def list_set(x: object, k: object, value: object) -> object:
    _pair_at("list-set!", x, k).car = value
    return UNSPECIFIED


@primitive("list-copy", 1)
def list_copy(x: object) -> object:
    """A fresh spine; an improper tail (or a non-list argument) is kept as it is."""
    items = []
    for p in _spine("list-copy", x):
        items.append(p.car)
        x = p.cdr
    return _prepend(items, x)


def _spine(proc: str, x: object) -> Iterator[Pair]:
    # The pairs of a possibly improper list; only a circular one is an error.
    slow: Any = x  # a pair fast has passed, once it moves (mypy cannot follow that)
    fast = x
    moved = False
    while type(fast) is Pair:
        yield fast
        fast = fast.cdr
        if moved:
            slow = slow.cdr
            if fast is slow:
                raise _circular(proc, None)
        moved = not moved


# --- searching --------------------------------------------------------------------------


def _compare(proc: str, compare: object) -> Callable[[object, object], bool]:
    from grl.scheme.calls import call

    return lambda a, b: is_true(call(compare, a, b))


def _member(proc: str, x: object, lst: object, same: Callable[[object, object], bool]) -> object:
    for p in pairs(proc, lst, 2):
        if same(x, p.car):
            return p
    return False


def _is(a: object, b: object) -> bool:
    from grl.scheme.lib.symbols import eq

    return eq(a, b)


@primitive("memq", 2)
def memq(x: object, lst: object) -> object:
    return _member("memq", x, lst, _is)


@primitive("memv", 2)
def memv(x: object, lst: object) -> object:
    return _member("memv", x, lst, eqv)


@primitive("member", 2, 3)
def member(x: object, lst: object, compare: object = None) -> object:
    same = equal if compare is None else _compare("member", compare)
    return _member("member", x, lst, same)


def _assoc(proc: str, x: object, alist: object, same: Callable[[object, object], bool]) -> object:
    for p in pairs(proc, alist, 2):
        entry = p.car
        if type(entry) is not Pair:
            from grl.reader.printer import write_string

            raise fail(
                f"{proc}: expected a pair in the association list, got {write_string(entry)}"
            )
        if same(x, entry.car):
            return entry
    return False


@primitive("assq", 2)
def assq(x: object, alist: object) -> object:
    return _assoc("assq", x, alist, _is)


@primitive("assv", 2)
def assv(x: object, alist: object) -> object:
    return _assoc("assv", x, alist, eqv)


@primitive("assoc", 2, 3)
def assoc(x: object, alist: object, compare: object = None) -> object:
    same = equal if compare is None else _compare("assoc", compare)
    return _assoc("assoc", x, alist, same)
