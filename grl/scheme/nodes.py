"""Node factories: the Python closures that compiled Scheme runs as.

Every node is `node(env) -> value`. Call nodes are generated from one template per
argument count (so the common calls pass arguments positionally and build no
list), in a tail and a non-tail flavour. Non-tail calls run closures to completion
through the trampoline; tail calls of closures return a `TailCall` instead.
Both attach the call's source span, and a backtrace frame, to any error that
passes through them.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from types import FunctionType
from typing import Any

from grl.errors import GrlError, SchemeError
from grl.reader.datum import NIL, UNSPECIFIED, Char, Pair, Symbol
from grl.scheme.primitives import LiftHooks, RuntimeValue, fail
from grl.scheme.procedures import (
    Args,
    Closure,
    Frame,
    Node,
    TailCall,
    apply_procedure,
    call_other,
    check_python_arity,
    procedure_name,
    resolve,
    run_closure,
)
from grl.scheme.scope import UNASSIGNED, UNBOUND, GlobalCell
from grl.source import Span

Globals = dict[Symbol, GlobalCell]
"""An interpreter's global variables by name."""

BACKTRACE_LIMIT = 40

LIBRARY_SOURCES: set[str] = set()
"""Sources of the libraries written in GRL (`Interpreter.load(path, library=True)`,
grl/behaviors/motors.grl): an error raised inside one of their procedures is the
mistake of the call that reached it from a program, and is located there."""


def locate(e: SchemeError, span: Span | None, proc: object) -> SchemeError:
    """Give `e` the span of the innermost call it came through, and a frame; an error
    coming out of a library procedure is moved to the program's call of it, named by
    that procedure (the library's line stays in the backtrace)."""
    if e.span is None:
        e.span = span
    elif (
        span is not None and e.span.source in LIBRARY_SOURCES and span.source not in LIBRARY_SOURCES
    ):
        e.span = span
        name = procedure_name(proc)
        if not e.message.startswith(f"{name}:"):
            e.message = f"{name}: {e.message}"
    bt = e.backtrace
    if len(bt) < BACKTRACE_LIMIT:
        bt.append((procedure_name(proc), span))
    return e


def convert(e: Exception, span: Span | None, proc: object, args: Args) -> BaseException:
    """Turn a Python exception escaping a primitive into a located Scheme error; a
    GrlError that has no location yet gets the call's."""
    if isinstance(e, GrlError):
        return e.located(span)
    if type(e).__name__ == "SchemeExit":
        return e
    name = procedure_name(proc)
    if isinstance(e, RecursionError):
        err = fail("recursion too deep (the Scheme stack is exhausted)")
    elif isinstance(e, ZeroDivisionError):
        err = fail(f"{name}: division by zero")
    elif isinstance(e, TypeError):
        try:
            check_python_arity(proc, args)
            err = fail(f"{name}: bad argument type ({e})")
        except SchemeError as arity:
            err = arity
    else:
        err = fail(f"{name}: {type(e).__name__}: {e}")
    err.span = span
    err.backtrace.append((name, span))
    return err


# Inline fast paths for the commonest primitives, guarded at run time by
# `cell.value is prim`: a program that redefines `+` gets the generic call.
INLINE_OPS = {
    "+": ("type(a0) is type(a1) and (type(a0) is int or type(a0) is float)", "a0 + a1"),
    "-": ("type(a0) is type(a1) and (type(a0) is int or type(a0) is float)", "a0 - a1"),
    "*": ("type(a0) is type(a1) and (type(a0) is int or type(a0) is float)", "a0 * a1"),
    "<": ("type(a0) is type(a1) and (type(a0) is int or type(a0) is float)", "a0 < a1"),
    ">": ("type(a0) is type(a1) and (type(a0) is int or type(a0) is float)", "a0 > a1"),
    "<=": ("type(a0) is type(a1) and (type(a0) is int or type(a0) is float)", "a0 <= a1"),
    ">=": ("type(a0) is type(a1) and (type(a0) is int or type(a0) is float)", "a0 >= a1"),
    "=": ("type(a0) is type(a1) and (type(a0) is int or type(a0) is float)", "a0 == a1"),
    "cons": ("True", "Pair(a0, a1)"),
    "car": ("type(a0) is Pair", "a0.car"),
    "cdr": ("type(a0) is Pair", "a0.cdr"),
    "null?": ("True", "a0 is NIL"),
    "pair?": ("True", "type(a0) is Pair"),
    "not": ("a0 is False or a0 is True", "a0 is False"),
    "eq?": (
        "type(a0) is not int and type(a0) is not float and type(a0) is not Char "
        "and not isinstance(a0, RuntimeValue) and not isinstance(a1, RuntimeValue)",
        "a0 is a1",
    ),
    "vector-ref": ("type(a0) is list and type(a1) is int and 0 <= a1 < len(a0)", "a0[a1]"),
    "zero?": ("type(a0) is int or type(a0) is float", "a0 == 0"),
}

BINARY_OPS = frozenset(["+", "-", "*", "<", ">", "<=", ">=", "=", "cons", "eq?", "vector-ref"])

_CALL_TEMPLATE = """
def make(op, prim, {params}span, globals=None):
    def node(env):
{bind}
{inline}
        f = {fetch}
        try:
            if type(f) is Closure:
{closure_case}
            if type(f) is FunctionType:
                return f({args})
{unbound}
            return {other}(f, ({args}{comma}))
        except SchemeError as e:
            raise locate(e, span, f) from None
        except Exception as e:
            raise convert(e, span, f, ({args}{comma})) from None
    return node
"""

_ARG_CODE = {"L": "env[x{i}]", "U": "env[0][x{i}]", "K": "x{i}", "N": "x{i}(env)"}
_OP_CODE = {"G": "op.value", "L": "env[op]", "U": "env[0][op]", "N": "op(env)"}


CallFactory = Callable[..., Node]
"""`make(op, prim, x0, ..., span, globals)`: the node of one call of a shape."""


@cache
def _call_factory(op_kind: str, arg_kinds: str, tail: bool, inline: str | None) -> CallFactory:
    """The factory of call nodes of one shape: the operator and each argument is a
    global cell (G, operator only), a slot of this frame (L) or of the one
    enclosing it (U), a constant (K, arguments only) or a node (N)."""
    src = _call_source(op_kind, arg_kinds, tail, inline)
    ns: dict[str, Any] = {
        "Closure": Closure,
        "FunctionType": FunctionType,
        "TailCall": TailCall,
        "run_closure": run_closure,
        "call_other": call_other,
        "apply_procedure": apply_procedure,
        "SchemeError": SchemeError,
        "resolve": resolve,
        "locate": locate,
        "convert": convert,
        "UNBOUND": UNBOUND,
        "fail": fail,
        "did_you_mean": did_you_mean,
        "Pair": Pair,
        "NIL": NIL,
        "Char": Char,
        "RuntimeValue": RuntimeValue,
    }
    exec(compile(src, f"<grl call {op_kind}{arg_kinds}{' tail' if tail else ''}>", "exec"), ns)
    factory: CallFactory = ns["make"]
    return factory


def _call_source(op_kind: str, arg_kinds: str, tail: bool, inline: str | None) -> str:
    """The Python text of `_call_factory`'s factory: _CALL_TEMPLATE filled in."""
    n = len(arg_kinds)
    args = ", ".join(f"a{i}" for i in range(n))
    comma = "," if n == 1 else ""
    bind = (
        "\n".join(f"        a{i} = {_ARG_CODE[k].format(i=i)}" for i, k in enumerate(arg_kinds))
        or "        pass"
    )
    if inline:
        guard, expr = INLINE_OPS[inline]
        inline_code = f"        if op.value is prim and ({guard}):\n            return {expr}"
    else:
        inline_code = ""
    unbound = (
        "            if f is UNBOUND:\n"
        "                raise fail(f'unbound variable: {op.name.name}'"
        " + did_you_mean(op.name.name, globals))"
        if op_kind == "G"
        else ""
    )
    return _CALL_TEMPLATE.format(
        params="".join(f"x{i}, " for i in range(n)),
        bind=bind,
        inline=inline_code,
        fetch=_OP_CODE[op_kind],
        closure_case=_closure_case(n, args, comma, tail),
        args=args,
        comma=comma,
        unbound=unbound,
        other="call_other" if tail else "apply_procedure",
    )


def _closure_case(n: int, args: str, comma: str, tail: bool) -> str:
    """The lines of a call node that call a closure `f` on `n` arguments."""
    if tail:
        return (
            f"                if f.simple == {n} or f.nreq == {n} and not f.rest "
            f"or f.rest and f.nreq <= {n}:\n"
            f"                    return TailCall(f, ({args}{comma}))\n"
            f"                return run_closure(f, ({args}{comma}))"
        )
    # The trampoline inlined for a closure whose frame is just its arguments.
    return (
        f"                if f.simple == {n}:\n"
        f"                    r = f.body([f.env, {args}])\n"
        f"                    return r if type(r) is not TailCall else resolve(r)\n"
        f"                return run_closure(f, ({args}{comma}))"
    )


class ArgSpec:
    """How a call site gets its operator or an argument: kind G, L, U, K or N (above)."""

    __slots__ = ("kind", "value")

    def __init__(self, kind: str, value: object) -> None:
        self.kind = kind
        self.value = value


def call_node(
    op: ArgSpec,
    args: list[ArgSpec],
    span: Span | None,
    tail: bool,
    inline: tuple[str, object] | None = None,
    globals: Globals | None = None,
) -> Node:
    """The node for a procedure call.

    `op` says how to get the procedure (a GlobalCell for kind G); `inline`
    (name, primitive) gives a fast path used while the global still holds that
    primitive; `globals`, the table an unbound operator's name is matched against
    for `(did you mean ...?)`, as a variable's is.
    """
    n = len(args)
    if n <= 4:
        name, prim = inline if inline else (None, None)
        factory = _call_factory(op.kind, "".join(a.kind for a in args), tail, name)
        return factory(op.value, prim, *[a.value for a in args], span, globals)
    nodes_ = [_as_node(a) for a in args]
    fetch: Node
    if op.kind == "G":
        cell = op.value
        assert type(cell) is GlobalCell

        def fetch_global(env: Frame) -> object:
            return _global_value(cell, span, globals)

        fetch = fetch_global
    else:
        fetch = _as_node(op)

    def node(env: Frame) -> object:
        f = fetch(env)
        argv = tuple(a(env) for a in nodes_)
        try:
            if type(f) is Closure:
                if tail and (f.nreq == n and not f.rest or f.rest and f.nreq <= n):
                    return TailCall(f, argv)
                return run_closure(f, argv)
            if type(f) is FunctionType:
                return f(*argv)
            return call_other(f, argv) if tail else apply_procedure(f, argv)
        except SchemeError as e:
            raise locate(e, span, f) from None
        except Exception as e:
            raise convert(e, span, f, argv) from None

    return node


def _as_node(a: ArgSpec) -> Node:
    i = a.value
    if a.kind == "L":
        return lambda env: env[i]
    if a.kind == "U":
        return lambda env: env[0][i]
    if a.kind == "K":
        return constant_node(a.value)
    node = a.value  # kind N: a node
    assert callable(node)
    return node


def _global_value(cell: GlobalCell, span: Span | None, globals: Globals | None = None) -> object:
    v = cell.value
    if v is UNBOUND:
        name = cell.name.name
        raise fail(f"unbound variable: {name}" + did_you_mean(name, globals)).located(span)
    return v


def constant_node(value: object) -> Node:
    return lambda env: value


def local_ref_node(depth: int, index: int, name: str, checked: bool, span: Span | None) -> Node:
    if checked:

        def node(env: Frame) -> object:
            for _ in range(depth):
                env = env[0]
            v = env[index]
            if v is UNASSIGNED:
                raise fail(f"variable {name} used before its definition").located(span)
            return v

        return node
    if depth == 0:
        return lambda env: env[index]
    if depth == 1:
        return lambda env: env[0][index]
    if depth == 2:
        return lambda env: env[0][0][index]

    def deep(env: Frame) -> object:
        for _ in range(depth):
            env = env[0]
        return env[index]

    return deep


def global_ref_node(cell: GlobalCell, span: Span | None, globals: Globals | None = None) -> Node:
    def node(env: Frame) -> object:
        v = cell.value
        if v is UNBOUND:
            raise fail(
                f"unbound variable: {cell.name.name}" + did_you_mean(cell.name.name, globals)
            ).located(span)
        return v

    return node


def did_you_mean(name: str, globals: Globals | None) -> str:
    """` (did you mean front?)` for the closest bound global name, or ''."""
    if not globals:
        return ""
    import difflib

    bound = [s.name for s, c in globals.items() if c.value is not UNBOUND]
    close = difflib.get_close_matches(name, bound, n=1, cutoff=0.75)
    return f" (did you mean {close[0]}?)" if close else ""


def local_set_node(depth: int, index: int, value_node: Node) -> Node:
    def node(env: Frame) -> object:
        v = value_node(env)
        for _ in range(depth):
            env = env[0]
        env[index] = v
        return UNSPECIFIED

    return node


def if_node(test: Node, then: Node, alt: Node) -> Node:
    """`if`, signal-aware: a run-time test builds a multiplexer of both arms."""

    def node(env: Frame) -> object:
        t = test(env)
        if t is False:
            return alt(env)
        if t is True or not isinstance(t, RuntimeValue):
            return then(env)
        return mux(t, resolve(then(env)), resolve(alt(env)))

    return node


def mux(test: RuntimeValue, then: object, alt: object) -> object:
    """The signal that is `then` in the cycles where `test` is true, else `alt`: the
    signal layer's hook (a run-time test exists only once that layer is installed)."""
    hook = LiftHooks.mux
    if hook is None:
        raise AssertionError("a run-time value without the signal layer's hooks")
    return hook(test, then, alt)


def sequence_node(nodes: list[Node]) -> Node:
    if not nodes:
        return constant_node(UNSPECIFIED)
    if len(nodes) == 1:
        return nodes[0]
    if len(nodes) == 2:
        first, last = nodes

        def node2(env: Frame) -> object:
            first(env)
            return last(env)

        return node2
    init, last = tuple(nodes[:-1]), nodes[-1]

    def node(env: Frame) -> object:
        for n in init:
            n(env)
        return last(env)

    return node
