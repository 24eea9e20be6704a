"""Scheme procedures at run time, and the trampoline that gives proper tail calls.

A compiled expression is a Python function `node(env)`. In tail position a call
does not call: it returns a `TailCall`, and whoever runs a closure body loops until
the value is not a `TailCall`. So a tail-recursive loop runs in constant Python
stack, and only non-tail calls nest.

A frame is a Python list: slot 0 is the enclosing frame, then the parameters, then
the body's local variables (see scope.FrameInfo).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from types import BuiltinFunctionType, FunctionType
from typing import Any

from grl.scheme.primitives import fail

Frame = list[Any]
"""A run-time frame: slot 0 the enclosing frame (None at top level), then the slots."""

Node = Callable[[Any], object]
"""A compiled expression: called with the run-time frame, it returns the value (in tail
position it may return a TailCall)."""

Args = Sequence[object]
"""The arguments of a call: a tuple, or a list a call node built."""


class Closure:
    """A procedure made by `lambda`."""

    __slots__ = ("body", "nreq", "rest", "pad", "env", "name", "simple")

    def __init__(
        self, body: Node, nreq: int, rest: bool, pad: list[object], env: Frame, name: str
    ) -> None:
        self.body = body
        # simple: the argument count when the frame is exactly [env, *args], else -1
        self.simple = nreq if not rest and not pad else -1
        self.nreq = nreq
        self.rest = rest
        self.pad = pad
        self.env = env
        self.name = name

    def arity_text(self) -> str:
        return f"at least {self.nreq}" if self.rest else f"exactly {self.nreq}"

    def scheme_repr(self) -> str:
        return f"#<procedure {self.name}>"


class CaseLambda:
    """A procedure made by `case-lambda`: the first clause whose arity fits runs."""

    __slots__ = ("clauses", "name")

    def __init__(self, clauses: list[Closure], name: str) -> None:
        self.clauses = clauses
        self.name = name

    def select(self, n: int) -> Closure:
        for c in self.clauses:
            if n == c.nreq or (c.rest and n >= c.nreq):
                return c
        raise fail(f"{self.name}: wrong number of arguments: no clause accepts {n}")

    def scheme_repr(self) -> str:
        return f"#<procedure {self.name}>"


class TailPrimitive:
    """A Python primitive allowed to return a `TailCall` (`apply`)."""

    __slots__ = ("fn", "scheme_name", "arity")

    def __init__(self, fn: Callable[..., object], name: str, arity: tuple[int, int | None]) -> None:
        self.fn = fn
        self.scheme_name = name
        self.arity = arity

    def scheme_repr(self) -> str:
        return f"#<procedure {self.scheme_name}>"


TAIL_PRIMITIVES: dict[str, TailPrimitive] = {}
"""The primitives that make tail calls (`apply`, `call/cc`, `call-with-values`) by their
Scheme name: bound in every interpreter beside `primitives.PRIMITIVES`."""


class TailCall:
    """A call left for the trampoline to make."""

    __slots__ = ("proc", "args")

    def __init__(self, proc: object, args: Args) -> None:
        self.proc = proc
        self.args = args


class ContinuationInvoked(BaseException):
    """Unwinds the Python stack to the `call/cc` whose continuation was invoked.

    A BaseException, so that neither `guard` nor Python `except Exception` in a
    primitive intercepts it; `dynamic-wind` sees it through try/finally."""

    def __init__(self, continuation: Continuation, value: object) -> None:
        self.continuation = continuation
        self.value = value


class Continuation:
    """An escaping continuation: valid while its `call/cc` is still running."""

    __slots__ = ("active",)

    def __init__(self) -> None:
        self.active = True

    def __call__(self, *vals: object) -> object:
        if not self.active:
            raise fail(
                "continuation invoked after its call/cc returned "
                "(this Scheme supports escaping continuations only)"
            )
        from grl.scheme.values import values

        raise ContinuationInvoked(self, values(*vals))

    def scheme_repr(self) -> str:
        return "#<continuation>"


PYTHON_FUNCTIONS = (FunctionType, BuiltinFunctionType)


def is_procedure(x: object) -> bool:
    t = type(x)
    return (
        t is Closure
        or t is CaseLambda
        or t is TailPrimitive
        or t is Continuation
        or t in PYTHON_FUNCTIONS
        or (callable(x) and not isinstance(x, type) and hasattr(x, "scheme_repr"))
    )


def procedure_name(x: object) -> str:
    name = getattr(x, "name", None) or getattr(x, "scheme_name", None)
    return name if isinstance(name, str) else "anonymous procedure"


def make_frame(f: Closure, args: Args) -> Frame:
    n = len(args)
    if n == f.nreq and not f.rest:
        frame = [f.env, *args]
    elif f.rest and n >= f.nreq:
        from grl.reader.datum import make_list

        frame = [f.env, *args[: f.nreq], make_list(args[f.nreq :])]
    else:
        raise fail(f"{f.name}: wrong number of arguments: expected {f.arity_text()}, got {n}")
    if f.pad:
        frame += f.pad
    return frame


def run_closure(f: Closure, args: Args) -> object:
    """Call closure `f` on `args` and run tail calls until a value comes out."""
    while True:
        r = f.body([f.env, *args] if f.simple == len(args) else make_frame(f, args))
        if type(r) is not TailCall:
            return r
        p, args = r.proc, r.args
        while type(p) is not Closure:
            if p is CALLCC:
                return run_escapable(*escape_args(args))
            r = call_other(p, args)
            if type(r) is not TailCall:
                return r
            p, args = r.proc, r.args
        f = p


class _CallCC:
    """The procedure of the TailCall that `call/cc` returns: (CALLCC, (f, k))."""

    __slots__ = ()


CALLCC = _CallCC()


def escape_args(args: Args) -> tuple[object, Continuation]:
    """The procedure and continuation of call/cc's TailCall, (CALLCC, (f, k))."""
    procedure, continuation = args
    assert type(continuation) is Continuation  # only call/cc makes a TailCall of CALLCC
    return procedure, continuation


def run_escapable(procedure: object, continuation: Continuation) -> object:
    """Run `(procedure continuation)` and the tail calls after it, returning wherever the
    continuation is invoked.

    The continuation of a call/cc in tail position is the return of this whole
    chain of tail calls, so one handler here serves every continuation the chain
    makes, and a loop through call/cc runs in constant Python stack.
    """
    ks = [continuation]
    args: Args = (continuation,)
    try:
        while True:
            r = (
                procedure.body(make_frame(procedure, args))
                if type(procedure) is Closure
                else call_other(procedure, args)
            )
            if type(r) is not TailCall:
                return r
            procedure, args = r.proc, r.args
            if procedure is CALLCC:
                procedure, inner = escape_args(args)
                ks.append(inner)
                args = (inner,)
    except ContinuationInvoked as jump:
        for x in ks:
            if jump.continuation is x:
                return jump.value
        raise
    finally:
        for x in ks:
            x.active = False


def call_other(procedure: object, args: Args) -> object:
    """Call anything that is not a Closure; may return a TailCall."""
    if isinstance(procedure, PYTHON_FUNCTIONS):  # neither can be subclassed
        return call_python(procedure, args)
    if type(procedure) is CaseLambda:
        return TailCall(procedure.select(len(args)), args)
    if type(procedure) is TailPrimitive:
        check_python_arity(procedure, args)
        return procedure.fn(*args)
    if callable(procedure) and hasattr(procedure, "scheme_repr"):
        return procedure(*args)
    from grl.reader.printer import write_string

    raise fail(f"not a procedure: {write_string(procedure)}")


def call_python(procedure: Callable[..., object], args: Args) -> object:
    try:
        return procedure(*args)
    except TypeError:
        check_python_arity(procedure, args)
        raise


def check_python_arity(procedure: object, args: Args) -> None:
    arity = getattr(procedure, "arity", None)
    if arity is None:
        return
    lo, hi = arity
    n = len(args)
    if n < lo or (hi is not None and n > hi):
        text = getattr(procedure, "arity_text", None) or (
            f"exactly {lo}" if lo == hi else f"at least {lo}" if hi is None else f"{lo} to {hi}"
        )
        raise fail(
            f"{procedure_name(procedure)}: wrong number of arguments: expected {text}, got {n}"
        )


def apply_procedure(procedure: object, args: Args) -> object:
    """Call any Scheme procedure from Python and return its final value."""
    if type(procedure) is Closure:
        return run_closure(procedure, args)
    result = call_other(procedure, args)
    if type(result) is TailCall:
        return resolve(result)
    return result


def resolve(result: object) -> object:
    """Run a TailCall (if `result` is one) to completion."""
    while type(result) is TailCall:
        procedure = result.proc
        if type(procedure) is Closure:
            return run_closure(procedure, result.args)
        if procedure is CALLCC:
            return run_escapable(*escape_args(result.args))
        result = call_other(procedure, result.args)
    return result


__all__ = [
    "Closure",
    "CaseLambda",
    "TailCall",
    "TailPrimitive",
    "TAIL_PRIMITIVES",
    "Continuation",
    "ContinuationInvoked",
    "apply_procedure",
    "run_closure",
    "resolve",
    "is_procedure",
]
