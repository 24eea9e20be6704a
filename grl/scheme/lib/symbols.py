"""R7RS booleans (6.3), symbols (6.5) and the equivalence predicates (6.1)."""

from __future__ import annotations

from fractions import Fraction

from grl.reader.datum import Char, MString, Symbol, equal, eqv, sym
from grl.reader.exact_complex import ExactComplex
from grl.scheme.lib.args import string_arg
from grl.scheme.primitives import primitive, runtime_primitive, wrong_type

# --- equivalence ------------------------------------------------------------------------

_BY_VALUE = frozenset((int, Fraction, float, ExactComplex, complex, Char))


def eq(a: object, b: object) -> bool:
    """eq?, for the procedures that search by it (memq, assq)."""
    # Numbers and characters are boxed anew in Python, so identity would make
    # (eq? 100000 100000) depend on caching; compare them by value, like eqv?.
    if a is b:
        return True
    return type(a) in _BY_VALUE and eqv(a, b)


is_eq = runtime_primitive("eq?", 2, any_type=True)(eq)


@runtime_primitive("eqv?", 2, any_type=True)
def is_eqv(a: object, b: object) -> bool:
    return eqv(a, b)


@runtime_primitive("equal?", 2, any_type=True)
def is_equal(a: object, b: object) -> bool:
    return equal(a, b)  # iterative and cycle-safe: no depth limit, always terminates


# --- booleans ---------------------------------------------------------------------------


@runtime_primitive("not", 1, any_type=True)
def not_(x: object) -> bool:
    return x is False


@primitive("boolean?", 1)
def is_boolean(x: object) -> bool:
    return type(x) is bool


@primitive("boolean=?", 2, None)
def boolean_eq(*args: object) -> bool:
    for i, x in enumerate(args, 1):
        if type(x) is not bool:
            raise wrong_type("boolean=?", "a boolean", x, i)
    return all(x is args[0] for x in args)


# --- symbols ----------------------------------------------------------------------------


@primitive("symbol?", 1)
def is_symbol(x: object) -> bool:
    return type(x) is Symbol


@primitive("symbol=?", 2, None)
def symbol_eq(*args: object) -> bool:
    for i, x in enumerate(args, 1):
        if type(x) is not Symbol:
            raise wrong_type("symbol=?", "a symbol", x, i)
    return all(x is args[0] for x in args)


@primitive("symbol->string", 1)
def symbol_to_string(x: object) -> MString:
    if type(x) is not Symbol:
        raise wrong_type("symbol->string", "a symbol", x)
    return MString(x.name)


@primitive("string->symbol", 1)
def string_to_symbol(s: object) -> Symbol:
    return sym(string_arg("string->symbol", s).s)


@primitive("string->uninterned-symbol", 1)
def string_to_uninterned_symbol(s: object) -> Symbol:
    """A symbol that is eq? to no other, even one with the same name."""
    return Symbol(string_arg("string->uninterned-symbol", s).s)


@primitive("symbol-interned?", 1)
def is_symbol_interned(x: object) -> bool:
    if type(x) is not Symbol:
        raise wrong_type("symbol-interned?", "a symbol", x)
    return x.interned
