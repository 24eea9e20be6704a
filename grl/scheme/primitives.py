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
from typing import Any, Protocol, TypeVar, cast

from grl.errors import SchemeError

PRIMITIVES: dict[str, Callable[..., Any]] = {}
"""Every registered primitive by its Scheme name, in registration order (the few that
make tail calls, `apply` and `call/cc`, are `procedures.TAIL_PRIMITIVES`)."""

F = TypeVar("F", bound=Callable[..., Any])


class RuntimeValue:
    """Marker base class of values that exist only at run time (signals)."""

    __slots__ = ()


class LiftHooks:
    """The hooks the signal layer installs; None until it does."""

    apply: Callable[[str, Callable[..., Any], tuple[Any, ...]], Any] | None = None
    mux: Callable[[object, object, object], Any] | None = None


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


def named(fn: F, name: str, nmin: int, nmax: int | None) -> F:
    """`fn` marked as the Scheme procedure `name` taking `nmin` to `nmax` arguments (None:
    any number): the attributes messages, arity checks and the printer read."""
    # Attributes of a function object are plain Python, but mypy knows only those of
    # Callable: grl/scheme sets these three here only (and runtime_primitive the two of
    # Lifting), so these are the ignores that stand for that.
    fn.scheme_name = name  # type: ignore[attr-defined]
    fn.arity = (nmin, nmax)  # type: ignore[attr-defined]
    fn.arity_text = _arity_text(nmin, nmax)  # type: ignore[attr-defined]
    return fn


def primitive(name: str, nmin: int = 0, nmax: int | None = -1) -> Callable[[F], F]:
    """Register a Python function as the Scheme procedure `name`.

    nmax = -1 (the default) means exactly nmin arguments; None means any number.
    """

    def register(fn: F) -> F:
        PRIMITIVES[name] = named(fn, name, nmin, nmin if nmax == -1 else nmax)
        return fn

    return register


class Lifting(Protocol):
    """A primitive made by `@runtime_primitive`: a function with the attributes of a
    primitive, plus `compute`, the operation a signal built from it computes every cycle
    (math_procedures.py replaces it for sqrt, log, expt, asin and acos, whose run-time
    results must be real: SPEC §5), and `lifts`, always True."""

    __name__: str
    scheme_name: str
    arity: tuple[int, int | None]
    compute: Callable[..., Any]
    lifts: bool

    def __call__(self, *args: Any) -> Any: ...


def runtime_primitive(
    name: str,
    nmin: int = 0,
    nmax: int | None = -1,
    *,
    any_type: bool = False,
    checks_first: bool = False,
) -> Callable[[Callable[..., Any]], Lifting]:
    """Register a primitive that lifts: applied to a signal it builds a signal.

    any_type: the primitive accepts every type (`not`, `eq?`), so the wrapper must
    look for run-time values before calling it rather than after a type error.
    checks_first: the primitive refuses, with a SchemeError, any argument that is not a
    number before it uses one (`+`, `<`, `clamp`), so a run-time value among them is
    sure to be refused: the wrapper looks for one first, as for any_type, and building
    a signal costs no exception (a raise and a printed message were most of the cost).
    """

    def register(fn: Callable[..., Any]) -> Lifting:
        lifted: Lifting  # the wrapper below, once its attributes are set

        if any_type or checks_first:

            def lifting(*args: object) -> object:
                for a in args:
                    if isinstance(a, RuntimeValue) and LiftHooks.apply is not None:
                        return LiftHooks.apply(name, lifted.compute, args)
                return fn(*args)
        else:

            def lifting(*args: object) -> object:
                try:
                    return fn(*args)
                except SchemeError:
                    if LiftHooks.apply is not None:
                        for a in args:
                            if isinstance(a, RuntimeValue):
                                return LiftHooks.apply(name, lifted.compute, args)
                    raise

        lifting.__name__ = fn.__name__
        lifting.__doc__ = fn.__doc__
        primitive(name, nmin, nmax)(lifting)
        lifting.compute = fn  # type: ignore[attr-defined]  # as in named()
        lifting.lifts = True  # type: ignore[attr-defined]
        # the attributes Lifting names are all set now, which mypy cannot follow on a function
        lifted = cast(Lifting, lifting)
        return lifted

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
