"""The registry of Scheme procedures written in Python, and the lifting seam.

A primitive is a plain Python function taking Scheme values positionally. It is
registered with `@primitive(name, nmin, nmax)` (nmax None: any number) and ends up
in the global environment of every `Interpreter`. A primitive reports a mistake by
raising `SchemeError` through `fail` or `wrong_type`; the evaluator adds the
location of the call and the backtrace.

The lifting seam (DESIGN.md): `RuntimeValue` marks values that exist only at run
time (signals). A primitive registered with `@runtime_primitive` is wrapped so that,
when it is applied to a `RuntimeValue`, the registered `apply` hook builds a
run-time computation instead. The wrapper looks for run-time values after the
primitive has refused its arguments with a type error, or first for the arithmetic
and comparisons (which are sure to refuse one) and the few that accept any type.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from grl.errors import SchemeError

PRIMITIVES: dict[str, Callable] = {}
"""Every registered primitive by its Scheme name, in registration order."""


class RuntimeValue:
    """Marker base class of values that exist only at run time (signals)."""

    __slots__ = ()


class LiftHooks:
    """The hooks the signal layer installs; None until it does."""

    apply: Callable[[str, Callable, tuple], Any] | None = None
    mux: Callable[..., Any] | None = None


def fail(message: str, *irritants: object) -> SchemeError:
    """A SchemeError to raise: `raise fail("car: not a pair", x)`."""
    from grl.scheme.conditions import error_object

    return error_object(message, irritants)


def wrong_type(proc: str, expected: str, got: object, position: int | None = None) -> SchemeError:
    """The error for an argument of the wrong type, e.g. `car: expected a pair, got 5`."""
    from grl.reader.printer import write_string

    where = f" (argument {position})" if position is not None else ""
    text = write_string(got)
    if len(text) > 80:  # a long list in a message helps nobody
        text = text[:76] + " ..."
    return fail(f"{proc}: expected {expected}{where}, got {text}")


def _arity_text(nmin: int, nmax: int | None) -> str:
    if nmax is None:
        return f"at least {nmin}"
    if nmin == nmax:
        return f"exactly {nmin}"
    return f"{nmin} to {nmax}"


def primitive(name: str, nmin: int = 0, nmax: int | None = -1) -> Callable[[Callable], Callable]:
    """Register a Python function as the Scheme procedure `name`.

    nmax = -1 (the default) means exactly nmin arguments; None means any number.
    """

    def register(fn: Callable) -> Callable:
        hi = nmin if nmax == -1 else nmax
        fn.scheme_name = name  # type: ignore[attr-defined]
        fn.arity = (nmin, hi)  # type: ignore[attr-defined]
        fn.arity_text = _arity_text(nmin, hi)  # type: ignore[attr-defined]
        PRIMITIVES[name] = fn
        return fn

    return register


def runtime_primitive(
    name: str,
    nmin: int = 0,
    nmax: int | None = -1,
    *,
    any_type: bool = False,
    checks_first: bool = False,
) -> Callable[[Callable], Callable]:
    """Register a primitive that lifts: applied to a signal it builds a signal.

    any_type: the primitive accepts every type (`not`, `eq?`), so the wrapper must
    look for run-time values before calling it rather than after a type error.
    checks_first: the primitive refuses, with a SchemeError, any argument that is not a
    number before it uses one (`+`, `<`, `clamp`), so a run-time value among them is
    sure to be refused: the wrapper looks for one first, as for any_type, and building
    a signal costs no exception (a raise and a printed message were most of the cost).
    """

    def register(fn: Callable) -> Callable:
        if any_type or checks_first:

            def lifting(*args: object) -> object:
                for a in args:
                    if isinstance(a, RuntimeValue) and LiftHooks.apply is not None:
                        return LiftHooks.apply(name, lifting.compute, args)
                return fn(*args)
        else:

            def lifting(*args: object) -> object:
                try:
                    return fn(*args)
                except SchemeError:
                    if LiftHooks.apply is not None:
                        for a in args:
                            if isinstance(a, RuntimeValue):
                                return LiftHooks.apply(name, lifting.compute, args)
                    raise

        lifting.__name__ = fn.__name__
        lifting.__doc__ = fn.__doc__
        # the operation a signal computes every cycle; math_procedures.py makes the compute
        # of sqrt, log, expt, asin and acos refuse complex results (SPEC §5)
        lifting.compute = fn  # type: ignore[attr-defined]
        lifting.lifts = True  # type: ignore[attr-defined]
        primitive(name, nmin, nmax)(lifting)
        return lifting

    return register


class Parameter:
    """A parameter object (`make-parameter`): call it to read its current value.

    `parameterize` rebinds `value` for a dynamic extent (restored by try/finally,
    so escapes restore it too).
    """

    __slots__ = ("value", "converter", "name")

    def __init__(self, value: object, converter: object = None, name: str = "parameter") -> None:
        self.converter = converter
        self.value = value
        self.name = name

    def __call__(self) -> object:
        return self.value

    def scheme_repr(self) -> str:
        return f"#<parameter {self.name}>"
