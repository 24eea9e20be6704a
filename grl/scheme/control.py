"""Control procedures of R7RS 6.10-6.11: apply, map, call/cc, dynamic-wind, values,
exceptions, parameters and promises."""

from __future__ import annotations

from collections.abc import Iterator

from grl.errors import SchemeError
from grl.reader.datum import NIL, UNSPECIFIED, MString, Pair, list_to_python, make_list
from grl.scheme.conditions import error_object, is_error_object
from grl.scheme.dynamic import handlers, payload, scheme_raise, signaled
from grl.scheme.forms_derived import Promise, force
from grl.scheme.primitives import Parameter, primitive, wrong_type
from grl.scheme.procedures import (
    CALLCC,
    TAIL_PRIMITIVES,
    Continuation,
    TailCall,
    TailPrimitive,
    apply_procedure,
    is_procedure,
)
from grl.scheme.values import as_tuple, values


def _list_items(x: object, proc: str, position: int) -> list[object]:
    out = list_to_python(x)
    if out is None:
        raise wrong_type(proc, "a proper list", x, position)
    return out


def _check_procedure(proc: str, f: object, position: int = 1) -> None:
    if not is_procedure(f):
        raise wrong_type(proc, "a procedure", f, position)


def _apply(f: object, *args: object) -> object:
    # (apply proc arg ... list): a tail call, so loops through apply run in constant space.
    # R7RS requires the list: (apply +) is an arity error, not (+).
    _check_procedure("apply", f)
    spread = list(args[:-1]) + _list_items(args[-1], "apply", len(args) + 1)
    return TailCall(f, tuple(spread))


TAIL_PRIMITIVES["apply"] = TailPrimitive(_apply, "apply", (2, None))


def _columns(proc: str, lists: tuple[object, ...]) -> Iterator[tuple[object, ...]]:
    """The argument tuples of map/for-each: the lists in lockstep, stopping at the
    shortest (so a circular list is fine beside a finite one)."""
    ps = list(lists)
    while True:
        pairs: list[Pair] = []
        for i, p in enumerate(ps):
            if type(p) is not Pair:
                if p is not NIL:
                    raise wrong_type(proc, "a proper list", lists[i], i + 2)
                return
            pairs.append(p)
        yield tuple(p.car for p in pairs)
        ps = [p.cdr for p in pairs]


@primitive("map", 2, None)
def scheme_map(f: object, *lists: object) -> object:
    _check_procedure("map", f)
    return make_list([apply_procedure(f, args) for args in _columns("map", lists)])


@primitive("for-each", 2, None)
def scheme_for_each(f: object, *lists: object) -> object:
    _check_procedure("for-each", f)
    for args in _columns("for-each", lists):
        apply_procedure(f, args)
    return UNSPECIFIED


def _vectors(proc: str, vs: tuple[object, ...]) -> list[list[object]]:
    for i, v in enumerate(vs):
        if type(v) is not list:
            raise wrong_type(proc, "a vector", v, i + 2)
    return [v for v in vs if type(v) is list]


@primitive("vector-map", 2, None)
def vector_map(f: object, *vs: object) -> object:
    _check_procedure("vector-map", f)
    return [apply_procedure(f, args) for args in zip(*_vectors("vector-map", vs))]


@primitive("vector-for-each", 2, None)
def vector_for_each(f: object, *vs: object) -> object:
    _check_procedure("vector-for-each", f)
    for args in zip(*_vectors("vector-for-each", vs)):
        apply_procedure(f, args)
    return UNSPECIFIED


def _strings(proc: str, ss: tuple[object, ...]) -> list[str]:
    for i, s in enumerate(ss):
        if type(s) is not MString:
            raise wrong_type(proc, "a string", s, i + 2)
    return [s.s for s in ss if type(s) is MString]


@primitive("string-map", 2, None)
def string_map(f: object, *ss: object) -> object:
    from grl.reader.datum import Char

    _check_procedure("string-map", f)
    out = []
    for chars in zip(*_strings("string-map", ss)):
        c = apply_procedure(f, tuple(Char(ch) for ch in chars))
        if type(c) is not Char:
            raise wrong_type("string-map", "a procedure returning characters", c)
        out.append(c.ch)
    return MString("".join(out))


@primitive("string-for-each", 2, None)
def string_for_each(f: object, *ss: object) -> object:
    from grl.reader.datum import Char

    _check_procedure("string-for-each", f)
    for chars in zip(*_strings("string-for-each", ss)):
        apply_procedure(f, tuple(Char(ch) for ch in chars))
    return UNSPECIFIED


@primitive("procedure?", 1)
def procedure_p(x: object) -> bool:
    return is_procedure(x)


# --- continuations and dynamic-wind ------------------------------------------------


def _call_cc(f: object) -> object:
    # escaping continuations; (f k) is a tail call (see procedures.run_escapable)
    _check_procedure("call/cc", f)
    return TailCall(CALLCC, (f, Continuation()))


TAIL_PRIMITIVES["call-with-current-continuation"] = TailPrimitive(
    _call_cc, "call-with-current-continuation", (1, 1)
)
TAIL_PRIMITIVES["call/cc"] = TailPrimitive(_call_cc, "call/cc", (1, 1))


@primitive("dynamic-wind", 3)
def dynamic_wind(before: object, thunk: object, after: object) -> object:
    for i, f in enumerate((before, thunk, after)):
        _check_procedure("dynamic-wind", f, i + 1)
    apply_procedure(before, ())
    try:
        return apply_procedure(thunk, ())
    finally:
        apply_procedure(after, ())


@primitive("values", 0, None)
def scheme_values(*xs: object) -> object:
    return values(*xs)


def _call_with_values(producer: object, consumer: object) -> object:
    # the consumer is called in tail position (R7RS 3.5)
    _check_procedure("call-with-values", producer, 1)
    _check_procedure("call-with-values", consumer, 2)
    return TailCall(consumer, as_tuple(apply_procedure(producer, ())))


TAIL_PRIMITIVES["call-with-values"] = TailPrimitive(_call_with_values, "call-with-values", (2, 2))


# --- exceptions ------------------------------------------------------------------


@primitive("with-exception-handler", 2)
def with_exception_handler(handler: object, thunk: object) -> object:
    _check_procedure("with-exception-handler", handler, 1)
    _check_procedure("with-exception-handler", thunk, 2)
    stack = handlers()
    n = len(stack)
    stack.append(handler)
    try:
        try:
            return apply_procedure(thunk, ())
        finally:
            del stack[n:]
    except SchemeError as e:
        if getattr(e, "signaled", False):
            raise
        # An error a primitive detected, unwound to here (see docs/scheme.md):
        # offer it to this handler in the outer dynamic environment.
        signaled(e)
        apply_procedure(handler, (payload(e),))
        return scheme_raise(
            error_object("exception handler returned from a non-continuable error", (payload(e),)),
            False,
        )


@primitive("raise", 1)
def scheme_raise_proc(obj: object) -> object:
    return scheme_raise(obj, False)


@primitive("raise-continuable", 1)
def raise_continuable(obj: object) -> object:
    return scheme_raise(obj, True)


@primitive("error", 1, None)
def scheme_error(message: object, *irritants: object) -> object:
    from grl.reader.printer import display_string

    text = message.s if type(message) is MString else display_string(message)
    return scheme_raise(error_object(text, irritants), False)


@primitive("error-object?", 1)
def error_object_p(x: object) -> bool:
    return is_error_object(x)


def _error(proc: str, x: object) -> SchemeError:
    if not is_error_object(x):
        raise wrong_type(proc, "an error object", x)
    return x


@primitive("error-object-message", 1)
def error_object_message(x: object) -> object:
    return MString(_error("error-object-message", x).message)


@primitive("error-object-irritants", 1)
def error_object_irritants(x: object) -> object:
    return make_list(_error("error-object-irritants", x).irritants)


@primitive("read-error?", 1)
def read_error_p(x: object) -> bool:
    return is_error_object(x) and getattr(x, "category", None) == "read"


@primitive("file-error?", 1)
def file_error_p(x: object) -> bool:
    return is_error_object(x) and getattr(x, "category", None) == "file"


# --- parameters and promises ---------------------------------------------------------


@primitive("make-parameter", 1, 2)
def make_parameter(value: object, converter: object = None) -> object:
    if converter is not None:
        _check_procedure("make-parameter", converter, 2)
        value = apply_procedure(converter, (value,))
    return Parameter(value, converter)


@primitive("force", 1)
def scheme_force(promise: object) -> object:
    return force(promise)


@primitive("make-promise", 1)
def make_promise(x: object) -> object:
    return x if type(x) is Promise else Promise(True, x)


@primitive("promise?", 1)
def promise_p(x: object) -> bool:
    return type(x) is Promise
