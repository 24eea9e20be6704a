"""The GRL signal forms, installed into an Interpreter for one signal table.

Definitions (`define-signal`, `define-input`, `define-output`, `define-register`,
`define-signal-procedure`, `define-group-type`) are special forms: they bind the
global Scheme name to the table's `Cell`, so everything built from the name refers
to the cell and follows its redefinitions. The rest are procedures: state elements,
`lift`, groups and the built-in group types, and the clock signals.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from grl.errors import GrlError, LinkError
from grl.reader.datum import UNSPECIFIED, Pair
from grl.scheme import Interpreter
from grl.scheme.compiler import Compiler, FormRegistry, Node, SpecialForm, bad_syntax, items
from grl.scheme.primitives import RuntimeValue, fail, wrong_type
from grl.scheme.procedures import apply_procedure, is_procedure, resolve
from grl.scheme.scope import Scope, identifier_symbol, is_identifier
from grl.signals.lifting import as_signal, install_hooks, run_time_result, runtime_value
from grl.signals.signal import (
    Cell,
    Clock,
    Computed,
    Field,
    Group,
    GroupType,
    Signal,
    StateElement,
    article,
)
from grl.signals.table import SignalTable
from grl.source import Span


def _named(fn: Callable[..., object], name: str, lo: int, hi: int | None) -> Callable[..., object]:
    fn.scheme_name = name  # type: ignore[attr-defined]
    fn.arity = (lo, hi)  # type: ignore[attr-defined]
    return fn


FORMS = FormRegistry()
"""The signal forms; their context is a `_Signals`."""

DEFINITIONS = (
    ("signal", "(define-signal name [expression])"),
    ("input", "(define-input name default)"),
    ("output", "(define-output name expression)"),
    ("register", "(define-register name initial-value)"),
)


class _Signals:
    """What the signal forms work on: the interpreter they bind names in, the signal
    table, and the group types defined so far."""

    __slots__ = ("interp", "table", "group_types")

    def __init__(self, interp: Interpreter, table: SignalTable) -> None:
        self.interp = interp
        self.table = table
        self.group_types: dict[tuple[Any, ...], GroupType] = {}


def install(interp: Interpreter, table: SignalTable) -> dict[str, Clock]:
    """Add the GRL signal forms to `interp`; returns the clock signals by name."""
    install_hooks()
    ctx = _Signals(interp, table)
    for role, shape in DEFINITIONS:
        interp.define(
            f"define-{role}",
            SpecialForm(f"define-{role}", _definition_form(ctx, role, shape), shape),
        )
    FORMS.install(interp, ctx)
    _define_group_type(
        ctx,
        "behavior",
        ("activation-level", "motor-vector"),
        {"activation-level": "activation-level", "motor-vector": "motor-vector"},
    )
    _define_group_type(ctx, "rt-vector", ("rotation", "translation"))
    _define_group_type(ctx, "xy-vector", ("x", "y"))
    clocks = {n: Clock((), n) for n in ("time", "dt", "cycle")}
    for n, clock in clocks.items():
        interp.define(n, clock)

    from grl.signals.vectors import install_vector_ops

    install_vector_ops(interp)
    return clocks


def _definition_form(ctx: _Signals, role: str, shape: str) -> Callable[..., Node]:
    """The handler of (define-X name expr): evaluate expr while defining `name` (for
    state keys); (define-signal name) alone declares it."""
    need_value = role != "signal"

    def handler(c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None) -> Node:
        parts = items(form, shape, span)
        if len(parts) not in ((3,) if need_value else (2, 3)) or not is_identifier(parts[1][0]):
            raise bad_syntax(form, shape, span)
        name = identifier_symbol(parts[1][0]).name
        value = (
            c.compile(parts[2][0], scope, False, parts[2][1] or span) if len(parts) == 3 else None
        )
        return lambda env: _define(ctx, role, name, value, env, span)

    return handler


def _define(
    ctx: _Signals, role: str, name: str, value: Node | None, env: object, span: Span | None
) -> Cell:
    """Run one definition: declare or define the cell `name` and bind its name to it."""
    table = ctx.table
    if value is None:  # (define-signal name): a declaration
        cell = table.declare(name, role, span)
        ctx.interp.define(cell.name, cell)
        return cell
    try:
        with table.defining(name):
            v = resolve(value(env))
    except GrlError as e:
        raise _reads_itself(e, role, name).located(span) from None
    try:
        definition = _make_definition(role, name, v, span)
    except GrlError as e:
        raise e.located(span) from None
    cell = table.define(name, definition, role, span)
    ctx.interp.define(cell.name, cell)
    return cell


def _reads_itself(e: GrlError, role: str, name: str) -> GrlError:
    """`(define-signal x (+ x 1))` before x is declared: the name is unbound only because
    its own definition reads it, so say that (at the reference) rather than `unbound
    variable: x`; any other error as it is."""
    if not e.message.startswith(f"unbound variable: {name}"):
        return e
    rest = e.message.removeprefix(f"unbound variable: {name}")
    if rest and not rest.startswith(" (did you mean"):
        return e  # a longer name that begins with this one
    return fail(
        f"define-{role} {name}: a signal cannot read itself in its own definition "
        f"(for feedback, declare it first with (define-signal {name}) and read it "
        f"through a state element, as in (previous {name} 0))"
    ).located(e.span)


def _make_definition(role: str, name: str, v: object, span: Span | None) -> object:
    if role == "input":
        from grl.signals.signal import Input

        return Input(name, runtime_value(v), span)
    if role == "register":
        return StateElement("register", (), runtime_value(v), ("register", name), span, name)
    if isinstance(v, RuntimeValue):
        return v
    if is_procedure(v):
        raise LinkError(
            f"define-{role} {name}: a procedure is not a signal (apply it to signals, or use lift)"
        )
    return as_signal(v)


@FORMS.special("define-signal-procedure", "(define-signal-procedure (name arg ...) body ...)")
def _define_signal_procedure(
    ctx: _Signals, c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None
) -> Node:
    # the same as define; the name is recorded on the procedure for messages
    parts = items(form, "(define-signal-procedure (name arg ...) body ...)", span)
    if len(parts) < 3 or type(parts[1][0]) is not Pair:
        raise bad_syntax(form, "(define-signal-procedure (name arg ...) body ...)", span)
    return c.compile(Pair(c.alias("define"), form.cdr, span), scope, tail, span)


@FORMS.special("define-group-type", "(define-group-type name field ...)")
def _define_group_type_form(
    ctx: _Signals, c: Compiler, form: Pair, scope: Scope, tail: bool, span: Span | None
) -> Node:
    parts = items(form, "(define-group-type name field ...)", span)
    if len(parts) < 2 or not all(is_identifier(x) for x, _ in parts[1:]):
        raise bad_syntax(form, "(define-group-type name field ...)", span)
    names = [identifier_symbol(x).name for x, _ in parts[1:] if is_identifier(x)]  # all are

    def node(env: object) -> object:
        _define_group_type(ctx, names[0], tuple(names[1:]))
        return UNSPECIFIED

    return node


def _define_group_type(
    ctx: _Signals, name: str, fields: tuple[Any, ...], accessors: dict[str, Any] | None = None
) -> GroupType:
    # the same definition again (a file loaded twice) is the same type, so groups
    # built before still fit the accessors made now
    gtype = ctx.group_types.setdefault((name, fields), GroupType(name, fields))
    interp = ctx.interp

    def construct(*xs: object) -> Group:
        if len(xs) != len(fields):
            raise fail(
                f"{name}: wrong number of arguments: expected exactly {len(fields)}, got {len(xs)}"
            )
        return Group(gtype, tuple(as_signal(x) if not isinstance(x, Signal) else x for x in xs))

    interp.define(name, _named(construct, name, len(fields), len(fields)))
    interp.define(
        f"{name}?",
        _named(lambda x: isinstance(x, Group) and x.gtype is gtype, f"{name}?", 1, 1),
    )
    for f in fields:
        acc = (accessors or {}).get(f, f"{name}-{f}")
        interp.define(acc, _named(_accessor(gtype, f, acc), acc, 1, 1))
    return gtype


# --- state elements ------------------------------------------------------------


def _state(ctx: _Signals, kind: str, inputs: tuple[Any, ...], init: object) -> StateElement:
    return StateElement(
        kind, tuple(as_signal(x) for x in inputs), runtime_value(init), ctx.table.state_key()
    )


FORMS.procedure("previous", 1, 2)(lambda ctx, x, init=False: _state(ctx, "previous", (x,), init))
FORMS.procedure("integrator", 1, 2)(lambda ctx, x, init=0.0: _state(ctx, "integrator", (x,), init))
FORMS.procedure("latch", 2, 3)(lambda ctx, v, g, init=False: _state(ctx, "latch", (v, g), init))
FORMS.procedure("rising-edge", 1, 1)(lambda ctx, b: _state(ctx, "rising-edge", (b,), False))
FORMS.procedure("falling-edge", 1, 1)(lambda ctx, b: _state(ctx, "falling-edge", (b,), False))
FORMS.procedure("toggle", 1, 2)(lambda ctx, b, init=False: _state(ctx, "toggle", (b,), init))
FORMS.procedure("true-time", 1, 1)(lambda ctx, b: _state(ctx, "true-time", (b,), 0.0))


@FORMS.procedure("lift", 1, 1)
def _lift(ctx: _Signals, f: object) -> object:
    if not is_procedure(f) and not callable(f):
        raise wrong_type("lift", "a procedure", f)
    name = (
        getattr(f, "name", None)
        or getattr(f, "scheme_name", None)
        or getattr(f, "__name__", None)
        or "lifted"
    )

    who = f"(lift {name})"
    if _is_scheme_procedure(f):
        # Scheme code sees Scheme data: a vector value is a list, and a list
        # it returns is a vector value again
        def every_cycle(*xs: object) -> object:
            r = apply_procedure(f, tuple(_to_scheme(x) for x in xs))
            return run_time_result(r, who, True)
    else:

        def every_cycle(*xs: object) -> object:  # a Python callable: values as they are
            return run_time_result(f(*xs), who, False)  # type: ignore[operator]

    def lifted(*args: object) -> object:
        if any(isinstance(a, RuntimeValue) for a in args):
            return Computed("call", tuple(as_signal(a) for a in args), fn=every_cycle, name=None)
        return apply_procedure(f, args)

    return _named(lifted, f"lifted {name}", 0, None)


def _is_scheme_procedure(f: object) -> bool:
    return type(f).__name__ in ("Closure", "CaseLambda") or hasattr(f, "scheme_name")


def _to_scheme(x: object) -> object:
    return x.tolist() if hasattr(x, "tolist") and hasattr(x, "shape") else x


def _accessor(gtype: GroupType, field: str, name: str) -> Callable[[object], object]:
    def access(x: object) -> object:
        if isinstance(x, Group):
            if x.gtype is not gtype:
                raise fail(f"{name}: expected {article(gtype.name)}, got {article(x.gtype.name)}")
            return x.component(field)
        if isinstance(x, Signal):
            return Field(x, gtype, field)
        raise wrong_type(name, article(gtype.name), x)

    return access


__all__ = ["install"]
